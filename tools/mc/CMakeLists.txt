shearagg_add_tool(mc-schedule SOURCES mc-schedule.cpp DEPS shearagg_handmade shearagg_mc)
shearagg_add_tool(population-update SOURCES population-update.cpp DEPS shearagg_handmade shearagg_dem shearagg_mc)
