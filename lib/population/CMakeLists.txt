# population: aggregates, snapshots, events, encounter results (docs/formats.md).
shearagg_add_module(population SOURCES population.cpp geometry.cpp history_csv.cpp snapshot_io.cpp encounter.cpp
                    DEPS shearagg_core shearagg_io nlohmann_json::nlohmann_json)
