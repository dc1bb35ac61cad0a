cmake_minimum_required(VERSION 3.20)
project(shearagg VERSION 0.1.0 LANGUAGES C CXX)   # C: FindHDF5 needs it

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(SHEARAGG_WERROR "Treat warnings as errors" OFF)
option(SHEARAGG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SHEARAGG_BENCH "Build the Google Benchmark programs" ON)
# Off by default: binaries built on a login node must run on the compute nodes. On one
# machine, ON makes Eigen's dense kernels 2.5-3x faster (docs/performance.md).
option(SHEARAGG_NATIVE "Compile for the build machine's CPU (-march=native)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
if(SHEARAGG_BENCH)
  find_package(benchmark REQUIRED)
endif()

# Common compile settings for every target of the project.
add_library(shearagg_options INTERFACE)
target_compile_options(shearagg_options INTERFACE -Wall -Wextra -Wpedantic)
if(SHEARAGG_WERROR)
  target_compile_options(shearagg_options INTERFACE -Werror)
endif()
if(SHEARAGG_NATIVE)
  target_compile_options(shearagg_options INTERFACE -march=native)
  # GCC 12 reports false -Wmaybe-uninitialized inside Eigen's AVX/AVX-512 kernels
  # (avxintrin.h, avx512fintrin.h); it would stop -Werror builds.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(shearagg_options INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()
if(SHEARAGG_SANITIZE)
  target_compile_options(shearagg_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(shearagg_options INTERFACE -fsanitize=address,undefined)
endif()
# Eigen: no OpenMP threads inside (2-core machine, processes run in parallel instead).
target_compile_definitions(shearagg_options INTERFACE EIGEN_DONT_PARALLELIZE)

# shearagg_add_module(NAME SOURCES ... DEPS ...): one static library per section of docs/model.md.
function(shearagg_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS" ${ARGN})
  add_library(shearagg_${name} STATIC ${M_SOURCES})
  target_include_directories(shearagg_${name} PUBLIC ${PROJECT_SOURCE_DIR}/lib)
  target_link_libraries(shearagg_${name} PUBLIC shearagg_options Eigen3::Eigen ${M_DEPS})
endfunction()

# Test labels (ctest -L / -LE). Every test program has at least one label of this list;
# CONTRIBUTING.md says what each means. "no_sanitizer" keeps a test out of
# `tools/dev.sh test-sanitize`.
set(SHEARAGG_TEST_LABELS
  unit tool regression docs workflow                            # kind of test
  core io population mc hydro contact dem morphology             # module under test
  long no_sanitizer)                                             # run-time classes
function(shearagg_check_labels name labels)
  list(LENGTH labels n_labels)
  if(n_labels EQUAL 0)
    message(FATAL_ERROR "${name}: give at least one label (LABELS \"kind;module\", see CONTRIBUTING.md)")
  endif()
  foreach(l IN LISTS labels)
    if(NOT l IN_LIST SHEARAGG_TEST_LABELS)
      message(FATAL_ERROR "${name}: unknown test label '${l}' (known: ${SHEARAGG_TEST_LABELS})")
    endif()
  endforeach()
endfunction()

# shearagg_add_test(NAME SOURCES ... DEPS ... LABELS "a;b"): a GoogleTest program registered
# with CTest, every test of it carrying all the labels.
include(GoogleTest)
function(shearagg_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  shearagg_check_labels(${name} "${T_LABELS}")
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE shearagg_options ${T_DEPS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    SHEARAGG_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
    SHEARAGG_TOOL_DIR="${PROJECT_BINARY_DIR}/tools"
    SHEARAGG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  # gtest_discover_tests splits a list given in PROPERTIES, so the labels are set by a
  # script that CTest reads after the discovered tests (they are listed in ${name}_TESTS).
  set(script ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
  file(WRITE ${script} "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${T_LABELS}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${script})
endfunction()

# shearagg_add_script_test(NAME LABELS "a;b" COMMAND ...): a test that is a command (a
# Python or CMake script), with the same label rules.
function(shearagg_add_script_test name)
  cmake_parse_arguments(S "" "" "LABELS;COMMAND" ${ARGN})
  shearagg_check_labels(${name} "${S_LABELS}")
  add_test(NAME ${name} COMMAND ${S_COMMAND})
  set_tests_properties(${name} PROPERTIES LABELS "${S_LABELS}")
endfunction()

# shearagg_add_tool(NAME SOURCES ... DEPS ...): one executable in tools/.
function(shearagg_add_tool name)
  cmake_parse_arguments(X "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${X_SOURCES})
  target_link_libraries(${name} PRIVATE shearagg_options ${X_DEPS} CLI11::CLI11)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tools)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools)
  install(TARGETS ${name} RUNTIME DESTINATION bin)
endfunction()

# shearagg_add_bench(NAME SOURCES ... DEPS ...): a Google Benchmark program (not a test).
function(shearagg_add_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;DEPS" ${ARGN})
  if(SHEARAGG_BENCH)
    add_executable(${name} ${B_SOURCES})
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    target_link_libraries(${name} PRIVATE shearagg_options ${B_DEPS} benchmark::benchmark)
  endif()
endfunction()

enable_testing()

# Each module, tool group and test group owns its CMakeLists.txt; add the ones present.
foreach(part IN ITEMS lib tools tests)
  file(GLOB subdirs LIST_DIRECTORIES true ${PROJECT_SOURCE_DIR}/${part}/*)
  list(SORT subdirs)
  foreach(d IN LISTS subdirs)
    if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
      add_subdirectory(${d})
    endif()
  endforeach()
endforeach()
