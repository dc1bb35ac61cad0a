run: bad
events: 10
model:
  config_version: 1
  dem:
    modle: ballistic
