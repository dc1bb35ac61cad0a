# Tests of the hydro module (docs/model.md section 3). Reference values in tests/data/hydro.
shearagg_add_test(test_hydro
  SOURCES test_resistance_functions.cpp test_system.cpp test_structure.cpp test_probe.cpp test_rigid_bodies.cpp
  DEPS shearagg_hydro LABELS "unit;hydro")
add_dependencies(test_hydro stokes-probe)
shearagg_add_bench(bench_hydro SOURCES bench_hydro.cpp DEPS shearagg_hydro)
