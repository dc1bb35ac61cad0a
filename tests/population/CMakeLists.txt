# Tests of lib/population: the history CSV, the population statistics (E1, E27) and digest.
shearagg_add_test(test_population SOURCES test_population.cpp DEPS shearagg_population LABELS "unit;population")
