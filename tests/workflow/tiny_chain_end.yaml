# Chain-end test (tests/workflow/test_workflow.py chain-end): population A, two realizations,
# at most 100 events in segments of 10 with the ballistic resolver; each chain ends at the
# first boundary at or after event 20 where gammadot t has reached end_gammadot_t (the test
# reads the histories to check where).
run: tiny_chain_end
populations: [A]
realizations: 2
seed_base: 700
events: 100
segment_events: 10
end_gammadot_t: 7000.0
end_min_events: 20
keep_encounters: false
analysis:
  sample_every: 10
  ar_event: 20
  ar_min_size: 3
  fractal_every: 20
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
