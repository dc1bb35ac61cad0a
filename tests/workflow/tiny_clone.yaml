# Committed-run test (test_workflow.py clone): two chains, segments of 10 events, the
# ballistic resolver (the mechanism, not the physics, is under test: a committed run that a
# fresh clone continues without redoing its finished segments).
run: tiny_clone
populations: [A, B]
realizations: 1
seed_base: 950
events: 40
segment_events: 10
keep_encounters: false
analysis:
  sample_every: 20
  ar_event: null
  ar_min_size: 3
  fractal_every: 20
  fractal_min_size: 4
  fractal_bootstrap: 100
  plot_every: 10
model:
  config_version: 1
  system:
    n0: 20
  dem:
    model: ballistic
