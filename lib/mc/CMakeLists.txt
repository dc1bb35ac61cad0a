# mc: the Monte Carlo population balance (docs/model.md section 2).
shearagg_add_module(mc SOURCES monte_carlo.cpp DEPS shearagg_population)
