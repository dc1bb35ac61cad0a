# End-to-end test (tests/workflow/test_workflow.py e2e): both populations, two realizations,
# 400 events in all with the ballistic resolver; per-event files kept.
run: tiny_ballistic
populations: [A, B]
realizations: 2
seed_base: 500
events: 100
segment_events: 50
keep_encounters: true
analysis:
  sample_every: 50
  ar_event: 50
  ar_min_size: 3
  fractal_every: 50
  fractal_min_size: 4
  fractal_bootstrap: 200
  plot_every: 10
  render_sizes: 2
model:
  config_version: 1
  system:
    n0: 24
  dem:
    model: ballistic
