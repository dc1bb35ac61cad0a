# Resume test (test_workflow.py resume): one realization, segments of 20 events, interrupted
# twice in the middle of a segment (Ctrl-C, then a hard kill) and restarted.
run: tiny_resume
populations: [A]
realizations: 1
seed_base: 900
events: 60
segment_events: 20
keep_encounters: false
analysis:
  sample_every: 40
  ar_event: null
  ar_min_size: 3
  fractal_every: 40
  fractal_min_size: 4
  fractal_bootstrap: 100
  plot_every: 10
model:
  config_version: 1
  system:
    n0: 20
  dem:
    model: ballistic
