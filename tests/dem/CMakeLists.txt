shearagg_add_test(test_dem_physics SOURCES test_dem_physics.cpp DEPS shearagg_dem LABELS "dem")
# Runs the explicit reference for ~1e6 steps per case: Release only (not under sanitizers).
shearagg_add_test(test_dem_agreement SOURCES test_dem_agreement.cpp DEPS shearagg_dem LABELS no_sanitizer)
shearagg_add_bench(bench_dem_encounter SOURCES bench_dem_encounter.cpp DEPS shearagg_dem)
shearagg_add_bench(bench_capture_efficiency SOURCES bench_capture_efficiency.cpp DEPS shearagg_dem)
shearagg_add_test(test_dem_tool SOURCES test_dem_tool.cpp DEPS shearagg_population LABELS "dem")
add_dependencies(test_dem_tool dem-encounter mc-schedule population-update)
shearagg_add_test(test_dem_golden SOURCES test_dem_golden.cpp DEPS shearagg_dem LABELS "dem")
shearagg_add_bench(dem_reference SOURCES dem_reference.cpp DEPS shearagg_dem)
