# LAMMPS' own force-style test harness (unittest/force-styles of the LAMMPS source: test_pair_style,
# test_fix_timestep) built against the project's LAMMPS library, without rebuilding LAMMPS, and run
# on this project's YAML files (tests/harness/*.yaml).  googletest comes from Debian's googletest
# package (its sources, /usr/src/googletest), libyaml from libyaml-dev.
#
#   cmake -S tests/harness -B build/harness -DLAMMPS_SOURCE_DIR=... -DLAMMPS_LIBRARY=.../liblammps.so
#   cmake --build build/harness
cmake_minimum_required(VERSION 3.16)
project(luding_harness LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/../../cmake")
set(LAMMPS_SOURCE_DIR "" CACHE PATH "LAMMPS source tree (the folder that holds src/ and unittest/)")
set(LAMMPS_LIBRARY "" CACHE FILEPATH "the liblammps.so the project built")
set(GOOGLETEST_SOURCE_DIR "/usr/src/googletest" CACHE PATH "googletest sources (Debian's googletest package)")
include(LAMMPSPluginInterface)
if(NOT EXISTS "${LAMMPS_LIBRARY}")
  message(FATAL_ERROR "LAMMPS_LIBRARY=${LAMMPS_LIBRARY}: no such file (the project's build/lammps/liblammps.so)")
endif()
if(NOT EXISTS "${GOOGLETEST_SOURCE_DIR}/CMakeLists.txt")
  message(FATAL_ERROR "no googletest sources in ${GOOGLETEST_SOURCE_DIR} (apt-get install googletest)")
endif()

set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
add_subdirectory(${GOOGLETEST_SOURCE_DIR} googletest EXCLUDE_FROM_ALL)
find_package(PkgConfig REQUIRED)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)

add_library(lammps SHARED IMPORTED)
set_target_properties(lammps PROPERTIES IMPORTED_LOCATION "${LAMMPS_LIBRARY}")
target_link_libraries(lammps INTERFACE LAMMPS::headers)
target_compile_definitions(lammps INTERFACE LAMMPS_EXCEPTIONS)

set(FORCE_STYLES "${LAMMPS_SOURCE_DIR}/unittest/force-styles")
add_library(style_tests STATIC ${FORCE_STYLES}/yaml_writer.cpp ${FORCE_STYLES}/error_stats.cpp
                               ${FORCE_STYLES}/test_config_reader.cpp ${FORCE_STYLES}/test_main.cpp)
# the inputs the YAML files name (in.empty) are LAMMPS' own
target_compile_definitions(style_tests PRIVATE TEST_INPUT_FOLDER=${FORCE_STYLES}/tests)
target_include_directories(style_tests PUBLIC ${FORCE_STYLES} ${LAMMPS_SOURCE_DIR}/unittest)
target_link_libraries(style_tests PUBLIC gmock gtest PkgConfig::YAML lammps)

foreach(tester test_pair_style test_fix_timestep)
  add_executable(${tester} ${FORCE_STYLES}/${tester}.cpp)
  target_link_libraries(${tester} PRIVATE style_tests)
endforeach()
