# CTest: the plugin loads both ways, the smoke deck runs serial and under MPI,
# and the set-up refuses bad tarballs.  Physics tests are pytest (tests/*.py).
set(DECKS ${CMAKE_CURRENT_SOURCE_DIR}/decks)
set(PLUGIN_DIR $<TARGET_FILE_DIR:ludingplugin>)
set(MPI_ROOT_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
                 OMPI_MCA_rmaps_base_oversubscribe=1 OMP_NUM_THREADS=1)
set(STYLES_LISTED "pair style plugin luding.*pair style plugin luding/omp.*fix style plugin grow.*fix style plugin dt/contact")

add_test(NAME plugin_from_path
         COMMAND ${LAMMPS_BINARY} -log none -in ${DECKS}/in.plugin_list)
set_tests_properties(plugin_from_path PROPERTIES
  ENVIRONMENT "LAMMPS_PLUGIN_PATH=${PLUGIN_DIR};${MPI_ROOT_ENV}"
  PASS_REGULAR_EXPRESSION "${STYLES_LISTED}")

add_test(NAME plugin_load_command
         COMMAND ${LAMMPS_BINARY} -log none -in ${DECKS}/in.plugin_load
                 -var plugin $<TARGET_FILE:ludingplugin>)
set_tests_properties(plugin_load_command PROPERTIES
  ENVIRONMENT "LAMMPS_PLUGIN_PATH=;${MPI_ROOT_ENV}"
  PASS_REGULAR_EXPRESSION "${STYLES_LISTED}")

add_test(NAME smoke_serial COMMAND ${LAMMPS_BINARY} -log none -in ${DECKS}/in.smoke)
add_test(NAME smoke_mpi2
         COMMAND ${MPIEXEC_EXECUTABLE} -np 2 ${LAMMPS_BINARY} -log none -in ${DECKS}/in.smoke)
set_tests_properties(smoke_serial smoke_mpi2 PROPERTIES
  ENVIRONMENT "LAMMPS_PLUGIN_PATH=${PLUGIN_DIR};${MPI_ROOT_ENV}"
  PASS_REGULAR_EXPRESSION "Loop time of .* for 1000 steps with 343 atoms"
  FAIL_REGULAR_EXPRESSION "ERROR|nan|NaN")

add_test(NAME setup_refuses_bad_tarball
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_tarball_refusal.sh)
