# MPI jobs: a PGA-ME run (Hopper; and simple_spread) over 2 and 3 ranks (and one stopped and resumed over them) must equal
# the one-process run bit for bit (tests/pga/pga_mpi_check_main.cc). Each job writes only
# into its own mkdtemp folder; 3 ranks on this 2-core machine are oversubscribed.
if(MIXME_WITH_MPI AND MPIEXEC_EXECUTABLE)
  add_executable(mixme_pga_mpi_check ${CMAKE_CURRENT_LIST_DIR}/pga_mpi_check_main.cc)
  target_link_libraries(mixme_pga_mpi_check PRIVATE mixme_experiment GTest::gtest)  # run_fixtures.h
  foreach(_method pga-mixme pga-single)
    foreach(_ranks 2 3)
      add_test(NAME pga.mpi_${_method}_${_ranks}_ranks_match_one_process
               COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${_ranks} --allow-run-as-root
                       --oversubscribe $<TARGET_FILE:mixme_pga_mpi_check> --method ${_method})
      set_tests_properties(pga.mpi_${_method}_${_ranks}_ranks_match_one_process PROPERTIES
          LABELS "pga;mpi" TIMEOUT 300 PASS_REGULAR_EXPRESSION "PGA MPI CHECK PASSED"
          ENVIRONMENT "MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
    endforeach()
  endforeach()
  # The particle world's transitions over ranks (continuous actions).
  add_test(NAME pga.mpi_pga-mixme_simple_spread_2_ranks_match_one_process
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --allow-run-as-root
                   --oversubscribe $<TARGET_FILE:mixme_pga_mpi_check> --method pga-mixme
                   --env simple_spread)
  set_tests_properties(pga.mpi_pga-mixme_simple_spread_2_ranks_match_one_process PROPERTIES
      LABELS "pga;mpi;particles" TIMEOUT 300 PASS_REGULAR_EXPRESSION "PGA MPI CHECK PASSED")
endif()
