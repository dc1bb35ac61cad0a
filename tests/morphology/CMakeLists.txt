shearagg_add_test(test_morphology
  SOURCES test_measures.cpp test_text_import.cpp test_statistics.cpp test_fractal_fit.cpp
  DEPS shearagg_morphology LABELS "unit;morphology")
shearagg_add_test(test_morphology_tools
  SOURCES test_morphology_tools.cpp
  DEPS shearagg_morphology shearagg_population nlohmann_json::nlohmann_json LABELS "tool;morphology")
add_dependencies(test_morphology_tools analyze-morphology fit-fractal)
shearagg_add_bench(bench_morphology SOURCES bench_morphology.cpp DEPS shearagg_morphology)
