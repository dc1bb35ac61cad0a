# hydro: Stokesian dynamics (docs/model.md section 3): two-sphere resistance functions,
# far-field grand mobility, grand resistance assembly, solvers, stokes-probe core.

# The resistance functions' coefficient series are computed from the recurrences (~0.4 s)
# once, at build time, by gen_resistance_table into generated/resistance_series_data.cpp of
# the build tree (compiled_series_table() of resistance_functions_series.hpp), and compiled in.
add_library(shearagg_hydro_series OBJECT resistance_functions_series.cpp)
target_include_directories(shearagg_hydro_series PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(shearagg_hydro_series PUBLIC shearagg_options)
add_executable(gen_resistance_table gen_resistance_table.cpp $<TARGET_OBJECTS:shearagg_hydro_series>)
target_link_libraries(gen_resistance_table PRIVATE shearagg_options)
target_include_directories(gen_resistance_table PRIVATE ${PROJECT_SOURCE_DIR}/lib)
set(SERIES_DATA ${CMAKE_CURRENT_BINARY_DIR}/generated/resistance_series_data.cpp)
add_custom_command(OUTPUT ${SERIES_DATA}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND gen_resistance_table ${SERIES_DATA}
  DEPENDS gen_resistance_table
  COMMENT "Tabulating the two-sphere resistance series (gen_resistance_table)")

shearagg_add_module(hydro
  SOURCES resistance_functions.cpp tensors.cpp far_field.cpp stokesian_system.cpp rigid_bodies.cpp probe.cpp
          $<TARGET_OBJECTS:shearagg_hydro_series> ${SERIES_DATA}
  DEPS shearagg_core)
