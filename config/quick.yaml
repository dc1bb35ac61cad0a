# shearagg quick run: the workflow's default configuration (docs/workflow.md).
# Both populations, a smaller system (N0 = 60) and fewer events than the reference run,
# two realizations each; sized to finish in well under 15 minutes on a 2-core machine.
run: quick
populations: [A, B]
realizations: 2
seed_base: 20240
events: 200
segment_events: 25
keep_encounters: false
analysis:
  sample_every: 50
  ar_event: null          # the AR distribution after the last event (600 is beyond this run)
  fractal_every: 100
  fractal_min_size: 8
  plot_every: 10
resources:
  segment_minutes_per_event: 0.5
# The run configuration of every (population, realization) minus population and seed
# (workflow/schemas/config.schema.json; unset keys take MODEL.md table 1 values).
model:
  config_version: 1
  system:
    n0: 60
  dem:
    model: ballistic      # the lead flips this to stokesian once dem-encounter provides it
