shearagg_add_tool(analyze-morphology SOURCES analyze-morphology.cpp DEPS shearagg_morphology CLI11::CLI11)
shearagg_add_tool(fit-fractal SOURCES fit-fractal.cpp DEPS shearagg_morphology CLI11::CLI11)
