# morphology: per-aggregate measures (E1, E21-E26), snapshot statistics (E27), the
# fractal fit (E28) with bootstrap CIs, the text aggregate list. docs/morphology.md.
shearagg_add_module(morphology
  SOURCES measures.cpp text_import.cpp statistics.cpp fractal_fit.cpp tables.cpp input.cpp
  DEPS shearagg_core nlohmann_json::nlohmann_json)
# Population snapshots are read through shearagg_population once that module exists
# (lib/population is added after lib/morphology, so test for its CMakeLists, not the target).
if(EXISTS ${PROJECT_SOURCE_DIR}/lib/population/CMakeLists.txt)
  target_link_libraries(shearagg_morphology PUBLIC shearagg_population)
  target_compile_definitions(shearagg_morphology PRIVATE SHEARAGG_MORPHOLOGY_HAVE_POPULATION_IO)
endif()
