run: bad
events: 10
realizations: 0
model:
  config_version: 1
