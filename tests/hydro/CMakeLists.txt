# Tests of the hydro module (docs/model.md section 3). Reference values in tests/data/hydro.
shearagg_add_test(test_hydro
  SOURCES test_resistance_functions.cpp test_system.cpp test_structure.cpp test_probe.cpp test_rigid_bodies.cpp
           test_far_field_inverse.cpp
  DEPS shearagg_hydro LABELS "unit;hydro")
add_dependencies(test_hydro stokes-probe)
shearagg_add_bench(bench_hydro SOURCES bench_hydro.cpp DEPS shearagg_hydro)
# Eigen LLT against OpenBLAS dpotrf (docs/performance.md "Per-step cost"); the LAPACK
# half only where Debian's single-threaded OpenBLAS is installed (not a dependency).
shearagg_add_bench(bench_dense_cholesky SOURCES bench_dense_cholesky.cpp DEPS Eigen3::Eigen)
find_library(SHEARAGG_OPENBLAS_SERIAL openblas PATHS /usr/lib/x86_64-linux-gnu/openblas-serial NO_DEFAULT_PATH)
if(SHEARAGG_BENCH AND SHEARAGG_OPENBLAS_SERIAL)
  target_compile_definitions(bench_dense_cholesky PRIVATE SHEARAGG_BENCH_LAPACK)
  target_link_libraries(bench_dense_cholesky PRIVATE ${SHEARAGG_OPENBLAS_SERIAL})
endif()
