# population: aggregates, snapshots, events, encounter results (docs/formats.md).
shearagg_add_module(population SOURCES geometry.cpp snapshot_io.cpp encounter.cpp
                    DEPS shearagg_core shearagg_io nlohmann_json::nlohmann_json)
# Users' own input (handmade.hpp): a snapshot from a text aggregate list and an event
# chosen by hand. It applies the DEM's contact rule and reads the morphology text
# format, so it is a target of its own above dem and morphology.
shearagg_add_module(handmade SOURCES handmade.cpp DEPS shearagg_dem shearagg_morphology)
