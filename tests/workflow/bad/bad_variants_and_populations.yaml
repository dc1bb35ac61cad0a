run: bad
events: 10
populations: [A]
variants:
  A: {population: A}
model:
  config_version: 1
