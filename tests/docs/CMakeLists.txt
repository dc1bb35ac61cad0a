# Documentation checks: docs generated from a source of truth must be current.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
shearagg_add_script_test(docs_config_current LABELS "docs;core"
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/gen-config-doc.py --check)
