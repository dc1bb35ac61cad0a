shearagg_add_test(test_dem_physics SOURCES test_dem_physics.cpp DEPS shearagg_dem LABELS "unit;dem")
# Runs the explicit reference for ~1e6 steps per case: Release only (not under sanitizers).
shearagg_add_test(test_dem_agreement SOURCES test_dem_agreement.cpp DEPS shearagg_dem LABELS "regression;dem;long;no_sanitizer")
shearagg_add_bench(bench_dem_encounter SOURCES bench_dem_encounter.cpp DEPS shearagg_dem)
shearagg_add_bench(bench_capture_efficiency SOURCES bench_capture_efficiency.cpp DEPS shearagg_dem)
shearagg_add_test(test_dem_tool SOURCES test_dem_tool.cpp DEPS shearagg_population LABELS "tool;dem")
add_dependencies(test_dem_tool dem-encounter mc-schedule population-update)
shearagg_add_test(test_dem_checkpoint SOURCES test_dem_checkpoint.cpp DEPS shearagg_dem LABELS "unit;dem")
shearagg_add_test(test_dem_golden SOURCES test_dem_golden.cpp DEPS shearagg_dem LABELS "regression;dem")
shearagg_add_bench(dem_reference SOURCES dem_reference.cpp DEPS shearagg_dem)
shearagg_add_bench(bench_dem_population SOURCES bench_dem_population.cpp DEPS shearagg_dem)
shearagg_add_bench(bench_rigid_network SOURCES bench_rigid_network.cpp DEPS shearagg_dem)
shearagg_add_test(test_dem_rigid SOURCES test_dem_rigid.cpp DEPS shearagg_dem LABELS "unit;dem")
shearagg_add_test(test_event_location SOURCES test_event_location.cpp DEPS shearagg_dem LABELS "unit;dem")
shearagg_add_test(test_rosenbrock_tableau SOURCES test_rosenbrock_tableau.cpp DEPS shearagg_dem LABELS "unit;dem")
shearagg_add_test(test_trajectory SOURCES test_trajectory.cpp DEPS shearagg_dem LABELS "tool;dem")
add_dependencies(test_trajectory dem-encounter mc-schedule population-update)
# The trajectories read back by meshio (XDMF) and ASE (extended XYZ) with Debian's Python.
add_test(NAME dem_trajectory_readers
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_trajectory_readers.py --bin ${PROJECT_BINARY_DIR}/tools)
set_tests_properties(dem_trajectory_readers PROPERTIES LABELS "tool;dem" TIMEOUT 300 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
# tools/render-movie.py on a tiny encounter trajectory (MP4 via ffmpeg, GIF, PNG, stills).
add_test(NAME dem_render_movie
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_render_movie.py
                 --bin ${PROJECT_BINARY_DIR}/tools --source ${PROJECT_SOURCE_DIR})
set_tests_properties(dem_render_movie PROPERTIES LABELS "tool;dem" TIMEOUT 300 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
