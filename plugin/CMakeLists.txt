# ludingplugin.so: Luding's cohesive-frictional contact model for LAMMPS.
#
#   cmake -S plugin -B build/plugin -DLAMMPS_SOURCE_DIR=/path/to/lammps
#   cmake --build build/plugin
#
# LAMMPS loads every *plugin.so in the folders of LAMMPS_PLUGIN_PATH, or one
# file with `plugin load /path/to/ludingplugin.so`.
cmake_minimum_required(VERSION 3.16)
project(ludingplugin VERSION 0.1.0 LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "Build out of source: cmake -S plugin -B build/plugin")
endif()
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/../cmake")
set(LAMMPS_SOURCE_DIR "" CACHE PATH "LAMMPS source tree (the folder that holds src/)")
include(LAMMPSPluginInterface)

# The OpenMP variant derives from LAMMPS' OPENMP package (ThrOMP): only build it
# when the LAMMPS it is loaded into has that package.
option(LUDING_OPENMP "Build pair_style luding/omp (LAMMPS must have the OPENMP package)" ON)

set(LUDING_SOURCES ludingplugin.cpp fix_atom_rows.cpp luding_coeffs.cpp luding_guard.cpp luding_model.cpp pair_luding.cpp fix_grow.cpp fix_wall_luding.cpp
  fix_dt_contact.cpp)
add_library(ludingplugin MODULE ${LUDING_SOURCES})
target_link_libraries(ludingplugin PRIVATE LAMMPS::headers)
target_compile_options(ludingplugin PRIVATE -Wall -Wextra)
# only lammpsplugin_init is exported: calls inside the plugin bind locally
# (no PLT), which lets the compiler inline the contact kernel
set_target_properties(ludingplugin PROPERTIES PREFIX "" SUFFIX ".so"
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

if(LUDING_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  target_sources(ludingplugin PRIVATE pair_luding_omp.cpp)
  target_include_directories(ludingplugin PRIVATE "${LAMMPS_SOURCE_DIR}/src/OPENMP")
  target_compile_definitions(ludingplugin PRIVATE LUDING_OPENMP LMP_OPENMP LAMMPS_OMP_COMPAT=4)
  target_link_libraries(ludingplugin PRIVATE OpenMP::OpenMP_CXX)
endif()

# The kk styles (pair_style luding/kk) against a LAMMPS built with the KOKKOS package and the Kokkos
# it used (Kokkos_DIR); every source then sees the kernel as device functions (LUDING_KOKKOS)
option(LUDING_KOKKOS "Build the KOKKOS styles (LAMMPS must have the KOKKOS package; set Kokkos_DIR)" OFF)
if(LUDING_KOKKOS)
  if(LUDING_OPENMP)
    message(FATAL_ERROR "LUDING_KOKKOS=on: set LUDING_OPENMP=off (the KOKKOS LAMMPS has no OPENMP package)")
  endif()
  find_package(Kokkos 4.5.01 REQUIRED CONFIG)
  target_sources(ludingplugin PRIVATE pair_luding_kokkos.cpp fix_neigh_history_luding_kokkos.cpp fix_grow_kokkos.cpp
                                      fix_wall_luding_kokkos.cpp)
  target_include_directories(ludingplugin PRIVATE "${LAMMPS_SOURCE_DIR}/src/KOKKOS")
  target_compile_definitions(ludingplugin PRIVATE LUDING_KOKKOS LMP_KOKKOS)
  target_link_libraries(ludingplugin PRIVATE Kokkos::kokkos)
endif()

install(TARGETS ludingplugin LIBRARY DESTINATION lib/lammps/plugins)

# Tests (CTest, with -DLUDING_TESTS=on as the project's set-up configures them) need a LAMMPS
# executable built with the PLUGIN package; asked for without one, configuring stops.
option(LUDING_TESTS "build the CTest tests (needs LAMMPS_BINARY)" OFF)
set(LAMMPS_BINARY "" CACHE FILEPATH "lmp executable used by the tests")
set(LUDING_PYTHON "" CACHE FILEPATH "Python with LAMMPS' module, used by the tests")
set(LUDING_HARNESS_DIR "" CACHE PATH "build folder of LAMMPS' force-style harness (tests/harness), or empty")
if(LUDING_TESTS)
  if(NOT LAMMPS_BINARY OR NOT EXISTS "${LAMMPS_BINARY}")
    message(FATAL_ERROR "LUDING_TESTS=on needs LAMMPS_BINARY, the lmp executable the tests run "
                        "(got '${LAMMPS_BINARY}')")
  endif()
  enable_testing()
  add_subdirectory(../tests tests)
endif()
