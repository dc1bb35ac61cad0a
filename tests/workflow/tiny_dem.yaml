# End-to-end test with the Stokesian-dynamics DEM (test_workflow.py e2e-dem): a few events only,
# and the movies (one per variant, few frames to keep the test short).
run: tiny_dem
populations: [A, B]
realizations: 2
seed_base: 700
events: 4
segment_events: 2
keep_encounters: false
analysis:
  sample_every: 2
  ar_event: null
  ar_min_size: 2
  fractal_every: 2
  fractal_min_size: 2
  fractal_bootstrap: 100
  plot_every: 1
  render_sizes: 1
movies:
  max_frames: 24
resources:
  segment_minutes_per_event: 30
model:
  config_version: 1
  system:
    n0: 8
  dem:
    model: stokesian
