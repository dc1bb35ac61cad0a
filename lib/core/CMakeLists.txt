# core: errors, units, configuration (schema embedded), RNG streams, atomic output, versions.
set(SCHEMA_FILE ${PROJECT_SOURCE_DIR}/workflow/schemas/config.schema.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SCHEMA_FILE})
file(READ ${SCHEMA_FILE} SCHEMA_TEXT)
configure_file(schema_text.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/schema_text.hpp @ONLY)
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/version.hpp @ONLY)

file(GLOB CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
shearagg_add_module(core SOURCES ${CORE_SOURCES} DEPS nlohmann_json::nlohmann_json)
target_include_directories(shearagg_core PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
