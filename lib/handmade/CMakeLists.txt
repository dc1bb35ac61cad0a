# handmade: users' own input (handmade.hpp): a snapshot from a text aggregate list and an
# event chosen by hand. It applies the DEM's contact rule, draws the event's random
# numbers as mc-schedule does and reads the morphology text format, so it sits on top.
shearagg_add_module(handmade SOURCES handmade.cpp DEPS shearagg_population shearagg_mc shearagg_contact shearagg_dem shearagg_morphology)
