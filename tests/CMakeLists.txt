# CTest: the plugin loads both ways, the smoke deck runs serial and under MPI, and the set-up
# refuses bad tarballs.  Each LAMMPS case goes through check_run.cmake: lmp's exit code, no
# ERROR or NaN, and the numbers the deck prints.  Physics tests are pytest (tests/*.py).
set(DECKS ${CMAKE_CURRENT_SOURCE_DIR}/decks)
set(CHECK_RUN ${CMAKE_CURRENT_SOURCE_DIR}/check_run.cmake)
set(PLUGIN_DIR $<TARGET_FILE_DIR:ludingplugin>)
set(MPI_ROOT_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
                 OMPI_MCA_rmaps_base_oversubscribe=1 OMP_NUM_THREADS=1)
set(STYLES_LISTED "pair style plugin luding.*pair style plugin luding/omp.*fix style plugin grow.*fix style plugin wall/luding.*fix style plugin dt/contact")
# after 1000 steps: total momentum zero to round-off, the adhesive lattice still holds its 6 contacts per sphere
set(SMOKE_CHECKS "momentum:0:1e-12|contacts_per_sphere:5:7|steps:1000:1000")

# run_check(NAME COMMAND-WORDS ... [EXPECT regex] [CHECKS list] [ENV list])
function(run_check name)
  cmake_parse_arguments(RC "" "EXPECT;CHECKS" "COMMAND;ENV" ${ARGN})
  string(REPLACE ";" "|" words "${RC_COMMAND}")
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} "-DCMD=${words}" "-DEXPECT=${RC_EXPECT}"
                                "-DCHECKS=${RC_CHECKS}" -P ${CHECK_RUN})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${RC_ENV};${MPI_ROOT_ENV}")
endfunction()

run_check(plugin_from_path COMMAND ${LAMMPS_BINARY} -log none -in ${DECKS}/in.plugin_list
          EXPECT "${STYLES_LISTED}" ENV "LAMMPS_PLUGIN_PATH=${PLUGIN_DIR}")
run_check(plugin_load_command COMMAND ${LAMMPS_BINARY} -log none -in ${DECKS}/in.plugin_load
                                      -var plugin $<TARGET_FILE:ludingplugin>
          EXPECT "${STYLES_LISTED}" ENV "LAMMPS_PLUGIN_PATH=")
run_check(smoke_serial COMMAND ${LAMMPS_BINARY} -log none -in ${DECKS}/in.smoke
          EXPECT "Loop time of .* for 1000 steps with 343 atoms" CHECKS "${SMOKE_CHECKS}"
          ENV "LAMMPS_PLUGIN_PATH=${PLUGIN_DIR}")
run_check(smoke_mpi2 COMMAND ${MPIEXEC_EXECUTABLE} -np 2 ${LAMMPS_BINARY} -log none -in ${DECKS}/in.smoke
          EXPECT "Loop time of .* on 2 procs for 1000 steps with 343 atoms" CHECKS "${SMOKE_CHECKS}"
          ENV "LAMMPS_PLUGIN_PATH=${PLUGIN_DIR}")

add_test(NAME setup_refuses_bad_tarball
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_tarball_refusal.sh)

# the rotating drum scene (inputs/drum): two types with their own blocks, fix pour, fix balance,
# three rotating region walls, on 2 ranks; no atom lost, no contact deeper than a radius, every
# type pair and the walls in contact (CTest's short variant: 2 x 500 particles, mostly still a
# thin layer of falling and bouncing spheres).  The bands are the adhesion's signature: the sticky
# type clusters and holds to the walls (measured 21-28 sticky contacts, 112-113 wall contacts on 1
# and 2 ranks), where the same drum without adhesion (grains plain) has 2 and 32
run_check(drum_mpi2 COMMAND ${MPIEXEC_EXECUTABLE} -np 2 ${LAMMPS_BINARY} -log none
                            -in ${CMAKE_CURRENT_SOURCE_DIR}/../inputs/drum/in.drum -var N 500 -var trot 2000
          EXPECT "drum: contacts by type pair: 1-1 [0-9]+ \\(normal tangential\\), 1-2 [0-9]+ \\(normal tangential\\), 2-2 [0-9]+ \\(all four modes\\)"
          CHECKS "atoms:1000:1000|contacts_11:1:30|contacts_12:1:40|contacts_22:10:100|wall_contacts:60:300|deep_overlaps:0:0|theta:0.3141:0.3142"
          ENV "LAMMPS_PLUGIN_PATH=${PLUGIN_DIR}")

# the hopper scene (inputs/hopper): a small silo filled and discharged through its orifice on
# 2 ranks; the outflow is recycled through the periodic boundary, so no sphere may be lost, mass
# must leave, and no contact (the rim's frozen spheres included) may be deeper than a radius;
# the mass discharged in 10 time units is friction's (measured 26.7 on 2 ranks, 30.3 on 1; with
# mu = 0.01 instead of 0.5: 56.8)
run_check(hopper_mpi2 COMMAND ${MPIEXEC_EXECUTABLE} -np 2 ${LAMMPS_BINARY} -log none
                              -in ${CMAKE_CURRENT_SOURCE_DIR}/../inputs/hopper/in.hopper -var R 5 -var H 8
                              -var D 4 -var tfill 6 -var tflow 10
          EXPECT "hopper: filled, [0-9]+ spheres"
          CHECKS "atoms:400:800|lost:0:0|discharged:18:40|deep_overlaps:0:0"
          ENV "LAMMPS_PLUGIN_PATH=${PLUGIN_DIR}")
# the drum in LAMMPS' own granular styles (its model granular knob: both types plain): no atom
# lost and the plain drum's contacts (measured 5, 6 and 2; ours with grains plain 6, 12 and 2):
# a law that clusters like the sticky type leaves the band
run_check(drum_granular_mpi2 COMMAND ${MPIEXEC_EXECUTABLE} -np 2 ${LAMMPS_BINARY} -log none
                                     -in ${CMAKE_CURRENT_SOURCE_DIR}/../inputs/drum/in.drum -var N 500 -var trot 2000
                                     -var model granular -var grains plain
          EXPECT "drum: contacts by type pair: 1-1 [0-9]+, 1-2 [0-9]+, 2-2 [0-9]+ \\(LAMMPS granular\\)"
          CHECKS "atoms:1000:1000|contacts_11:1:20|contacts_12:1:30|contacts_22:0:9|theta:0.3141:0.3142"
          ENV "LAMMPS_PLUGIN_PATH=${PLUGIN_DIR}")

# LAMMPS' own force-style harness (tests/harness: test_pair_style of LAMMPS' unittest/force-styles,
# built by the set-up against the project's LAMMPS) on the project's YAML files: plain (newton on
# and off, restart, nofdotr, write_data), omp and extract, against the reference forces, stress and
# energies the files hold
if(LUDING_HARNESS_DIR AND EXISTS ${LUDING_HARNESS_DIR}/test_pair_style)
  file(GLOB HARNESS_YAML ${CMAKE_CURRENT_SOURCE_DIR}/harness/pair-*.yaml)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/harness)
  foreach(yaml ${HARNESS_YAML})
    get_filename_component(name ${yaml} NAME_WE)
    add_test(NAME harness_${name}
             COMMAND ${CMAKE_COMMAND} -E env LAMMPS_PLUGIN_PATH=${PLUGIN_DIR} OMP_PROC_BIND=false
                     ${LUDING_HARNESS_DIR}/test_pair_style ${yaml}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/harness)
  endforeach()
else()
  message(STATUS "LAMMPS' force-style harness not built (LUDING_HARNESS_DIR '${LUDING_HARNESS_DIR}'): its tests are left out")
endif()
