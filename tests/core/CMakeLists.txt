# Tests of lib/core: the run configuration against its schema (docs/config.md).
shearagg_add_test(test_core_config SOURCES test_config.cpp DEPS shearagg_core LABELS "unit;core")
