# SLURM test (test_workflow.py slurm, label "slurm"): the Stokesian DEM for a few events,
# run once locally and once through workflow/profiles/slurm on a one-node SLURM
# (tools/slurm-local.sh); every snapshot, table, fit and summary must be identical.
run: tiny_slurm
populations: [A, B]
realizations: 1
seed_base: 800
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
resources:
  segment_minutes_per_event: 5
model:
  config_version: 1
  system:
    n0: 8
  dem:
    model: stokesian
