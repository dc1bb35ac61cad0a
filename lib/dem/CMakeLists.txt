# dem: one encounter (docs/model.md section 5): placement, resolvers, outcome.
file(GLOB DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
shearagg_add_module(dem SOURCES ${DEM_SOURCES} DEPS shearagg_population shearagg_io shearagg_hydro shearagg_contact)
