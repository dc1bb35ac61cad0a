# Documentation that is generated from a source of truth must be current.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME docs_config_current COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/gen-config-doc.py --check)
set_tests_properties(docs_config_current PROPERTIES LABELS "docs")
