# shearagg reference run (docs/model.md table 1): N0 = 200, three realizations per population.
# Each chain runs to the AR sample at 600 events and on to gammadot t = 40 000, whichever
# comes later (docs/workflow.md, "Run length of the reference run" and "Chain ends"): the
# end rule below stops each chain at the first segment boundary at or after event 600 where
# it has reached 40 000, and `events` is only the most a chain may run. A r0 and A r2 passed
# 40 000 near events 565-600 (A's doubling cycles: ~200 events, 13 700-17 100 in gammadot
# t), so they end at 600; A r1 stood at 36 964 at event 600 (40 000 near event 720). B,
# whose cycles are longer, needs ~1000-1200 (measured on its chains at event 500). The caps
# (A 900, B 1500) leave a margin and cost nothing where a chain ends earlier. Segments of
# 50 events. (Until 2026-12-25 the chains ran fixed lengths, A 750 and B 1200; the
# committed segments stay valid.)
run: reference
variants:                 # name: population model + model overrides (docs/workflow.md)
  # A with the exact far-field coupling: on its compact aggregates 5x closer to the tight
  # solution at the same cost (docs/dem.md, "The far field at the stage points"); its
  # far_field_refresh stays at 0.01, the value its chains were started with (the default
  # became 0.005 on 2026-12-21: the larger aggregate of a compact A pair barely deforms,
  # so the exact coupling rebuilds it about once per encounter either way). B runs the
  # defaults (reused far field, f 0.005, the lag-corrected error estimate: docs/dem.md,
  # "The embedded solution on spring modes"); its chains were restarted on 2026-12-21.
  A: {population: A, events: 900, model: {hydrodynamics: {far_field_coupling: exact, far_field_refresh: 0.01}}}
  B: {population: B}
realizations: 3
seed_base: 20240
events: 1500
end_gammadot_t: 40000.0
end_min_events: 600
segment_events: 50
keep_encounters: false
analysis:
  sample_every: 100
  ar_event: 600
  ar_min_size: 5
  fractal_every: 100
  fractal_min_size: 8
  plot_every: 10
resources:
  # SLURM only (a local run ignores it). B's events of 65-128 particles cost 3.3 CPU min
  # each in the committed records and grow as N^2.4, so 8 min per event asks ~6.7 h per
  # 50-event segment; a segment stopped at its limit continues from its checkpoint
  # (workflow/profiles/slurm: restart-times; docs/workflow.md "Cluster").
  segment_minutes_per_event: 8.0
  segment_mem_mb: 4000
model:
  config_version: 1
  system:
    n0: 200
  dem:
    model: stokesian
