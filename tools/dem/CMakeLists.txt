shearagg_add_tool(dem-encounter SOURCES dem-encounter.cpp DEPS shearagg_dem)
