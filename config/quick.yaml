# shearagg quick run: the workflow's default configuration (docs/workflow.md).
# Both populations, a smaller system (N0 = 24) and fewer events than the reference run,
# two realizations each, with the Stokesian-dynamics DEM at a looser integrator tolerance
# (dem.abs_tol = 1e-4 instead of 1e-5: same outcomes, ~0.1 a phase error of a tumble,
# docs/dem.md); sized to finish in well under 15 minutes on a 2-core machine.
run: quick
variants:                 # name: population model + model overrides (docs/workflow.md)
  A: {population: A}
  B: {population: B}
realizations: 2
seed_base: 20240
events: 30
segment_events: 10
keep_encounters: false
analysis:
  sample_every: 10
  ar_event: null          # the AR distribution after the last event (600 is beyond this run)
  fractal_every: 10
  fractal_min_size: 4
  plot_every: 5
resources:
  segment_minutes_per_event: 1.0
# The run configuration of every (population, realization) minus population and seed
# (workflow/schemas/config.schema.json; unset keys take docs/model.md table 1 values).
model:
  config_version: 1
  system:
    n0: 24
  dem:
    model: stokesian
    abs_tol: 1.0e-4
