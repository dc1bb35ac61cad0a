# Documentation checks: docs generated from a source of truth must be current, and the
# equation index of docs/model.md must match the equation citations of the code.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
shearagg_add_script_test(docs_config_current LABELS "docs;core"
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/gen-config-doc.py --check)
shearagg_add_script_test(Docs.ModelIndexMatchesCode LABELS "docs"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_model_index.py --root ${PROJECT_SOURCE_DIR})
# The check itself: every kind of disagreement it is meant to catch is caught.
shearagg_add_script_test(Docs.ModelIndexCheckCanFail LABELS "docs"
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_model_index.py --root ${PROJECT_SOURCE_DIR} --self-test)
