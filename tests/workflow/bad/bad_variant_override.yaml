run: bad
events: 10
variants:
  B_slow: {population: B, model: {system: {shear_rate: -5}}}
model:
  config_version: 1
