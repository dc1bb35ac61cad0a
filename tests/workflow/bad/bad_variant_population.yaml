run: bad
events: 10
variants:
  C: {population: C}
model:
  config_version: 1
