# Variants test (test_workflow.py variants): population A, and B at two shear rates
# (B_10 has the default 10 1/s), the ballistic resolver, one realization each. A runs
# for its own number of events (30; the B variants the run's 60).
run: tiny_variants
variants:
  A: {population: A, events: 30}
  B_5: {population: B, model: {system: {shear_rate: 5.0}}}
  B_10: {population: B}
realizations: 1
seed_base: 600
events: 60
segment_events: 30
keep_encounters: false
analysis:
  sample_every: 30
  ar_event: null
  ar_min_size: 3
  fractal_every: 30
  fractal_min_size: 3
  fractal_bootstrap: 100
  plot_every: 10
  render_sizes: 2
model:
  config_version: 1
  system:
    n0: 24
  dem:
    model: ballistic
