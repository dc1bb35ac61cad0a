# PyYAML (YAML 1.1) reads 5e-7 (no dot) as a string: the schema must reject it clearly.
run: bad
events: 10
model:
  config_version: 1
  system:
    radius: 5e-7
