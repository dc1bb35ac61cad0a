run: bad
events: 100
analysis:
  sample_every: 30
  fractal_every: 100
model:
  config_version: 1
