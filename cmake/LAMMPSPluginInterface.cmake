# Compile settings a LAMMPS plugin needs to match the LAMMPS it is loaded into.
#
# Input:  LAMMPS_SOURCE_DIR  top of a LAMMPS source tree (the folder holding src/)
# Output: imported interface target LAMMPS::headers
#
# A plugin is loaded with dlopen() into a running LAMMPS executable, so it only
# needs LAMMPS' headers; the symbols come from liblammps at load time.  What must
# agree with the LAMMPS build: the integer sizes (LAMMPS_SMALLBIG, the default),
# MPI (or the STUBS library of a serial build) and, for /omp styles, OpenMP.

if(NOT LAMMPS_SOURCE_DIR)
  message(FATAL_ERROR "Set LAMMPS_SOURCE_DIR to a LAMMPS source tree (the folder that holds src/)")
endif()
get_filename_component(LAMMPS_SOURCE_DIR "${LAMMPS_SOURCE_DIR}" ABSOLUTE)
if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/src/lammps.h")
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR=${LAMMPS_SOURCE_DIR} is not a LAMMPS source tree: no src/lammps.h")
endif()
if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/src/lammpsplugin.h")
  message(FATAL_ERROR "LAMMPS in ${LAMMPS_SOURCE_DIR} has no plugin interface (src/lammpsplugin.h); "
                      "use LAMMPS 8Apr2021 or newer")
endif()

file(STRINGS "${LAMMPS_SOURCE_DIR}/src/version.h" _lmp_version REGEX "LAMMPS_VERSION")
string(REGEX REPLACE ".*\"(.*)\".*" "\\1" LAMMPS_VERSION_STRING "${_lmp_version}")
message(STATUS "Building against LAMMPS ${LAMMPS_VERSION_STRING} in ${LAMMPS_SOURCE_DIR}")

set(LAMMPS_SIZES "smallbig" CACHE STRING "Integer sizes of the LAMMPS build (smallbig, bigbig, smallsmall)")
string(TOUPPER "${LAMMPS_SIZES}" _lmp_sizes)

add_library(LAMMPS::headers INTERFACE IMPORTED)
target_include_directories(LAMMPS::headers INTERFACE "${LAMMPS_SOURCE_DIR}/src")
target_compile_definitions(LAMMPS::headers INTERFACE LAMMPS_${_lmp_sizes})

option(LUDING_MPI "LAMMPS was built with MPI" ON)
if(LUDING_MPI)
  set(MPI_CXX_SKIP_MPICXX TRUE)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(LAMMPS::headers INTERFACE MPI::MPI_CXX)
  target_compile_definitions(LAMMPS::headers INTERFACE MPICH_SKIP_MPICXX OMPI_SKIP_MPICXX _MPICC_H)
else()
  target_include_directories(LAMMPS::headers INTERFACE "${LAMMPS_SOURCE_DIR}/src/STUBS")
endif()
