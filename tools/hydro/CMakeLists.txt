shearagg_add_tool(stokes-probe SOURCES stokes-probe.cpp DEPS shearagg_hydro)
