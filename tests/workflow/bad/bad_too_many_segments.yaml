run: bad
events: 100000
segment_events: 10
model:
  config_version: 1
