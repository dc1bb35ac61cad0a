shearagg_add_test(test_mc_config SOURCES test_config.cpp DEPS shearagg_core)
