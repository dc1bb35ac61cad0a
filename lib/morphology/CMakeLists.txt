# morphology: per-aggregate measures (E1, E21-E26), snapshot statistics (E27), the
# fractal fit (E28) with its input selection and bootstrap CIs, the text aggregate list.
# docs/morphology.md.
shearagg_add_module(morphology
  SOURCES measures.cpp text_import.cpp statistics.cpp fractal_fit.cpp fit_inputs.cpp tables.cpp input.cpp
  DEPS shearagg_core shearagg_population nlohmann_json::nlohmann_json)
