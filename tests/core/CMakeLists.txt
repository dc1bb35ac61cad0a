# Tests of lib/core: the run configuration against its schema (docs/config.md).
shearagg_add_test(test_core_config SOURCES test_config.cpp DEPS shearagg_core LABELS "unit;core")
# The module layering: includes and CMake DEPS against the table of docs/architecture.md.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
shearagg_add_script_test(Layering.IncludesFollowTheDeclaredDependencies LABELS "docs;core"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py --root ${PROJECT_SOURCE_DIR})
