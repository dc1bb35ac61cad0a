# hydro: Stokesian dynamics (docs/model.md section 3): two-sphere resistance functions,
# far-field grand mobility, grand resistance assembly, solvers, stokes-probe core.
shearagg_add_module(hydro
  SOURCES resistance_functions.cpp tensors.cpp far_field.cpp stokesian_system.cpp rigid_bodies.cpp probe.cpp
  DEPS shearagg_core)
