# MPI job: 2 and 8 ranks must give bitwise the results of one process; a failing rank must abort
# the job with its message instead of hanging (TIMEOUT catches a hang).
if(MIXME_WITH_MPI AND TARGET mixme_rollout AND MPIEXEC_EXECUTABLE)
  add_executable(mixme_mpi_check ${CMAKE_CURRENT_LIST_DIR}/mpi_check_main.cc)
  target_link_libraries(mixme_mpi_check PRIVATE mixme_rollout)
  target_compile_definitions(mixme_mpi_check PRIVATE MIXME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(_mpirun ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --allow-run-as-root --oversubscribe)
  add_test(NAME rollout.mpi_matches_one_process
           COMMAND ${_mpirun} $<TARGET_FILE:mixme_mpi_check>)
  set_tests_properties(rollout.mpi_matches_one_process PROPERTIES
      LABELS "rollout;mpi" TIMEOUT 120 PASS_REGULAR_EXPRESSION "MPI CHECK PASSED"
      ENVIRONMENT "MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
  # 8 ranks on this 2-core machine (oversubscribed): chunks land on ranks in ever new orders.
  add_test(NAME rollout.mpi_8_ranks_match_one_process
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 8 --allow-run-as-root
                   --oversubscribe $<TARGET_FILE:mixme_mpi_check>)
  set_tests_properties(rollout.mpi_8_ranks_match_one_process PROPERTIES
      LABELS "rollout;mpi" TIMEOUT 300 PASS_REGULAR_EXPRESSION "MPI CHECK PASSED"
      ENVIRONMENT "MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
  add_test(NAME rollout.mpi_failing_rank_aborts
           COMMAND ${_mpirun} $<TARGET_FILE:mixme_mpi_check> --fail-on-rank 1)
  set_tests_properties(rollout.mpi_failing_rank_aborts PROPERTIES
      LABELS "rollout;mpi" TIMEOUT 60
      PASS_REGULAR_EXPRESSION "MPI rank 1: deliberate failure in the evaluator"
      ENVIRONMENT "MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
endif()

# `mixme bench` end to end (short): the table, and the MPI mode under mpirun.
if(TARGET mixme_cli)
  add_test(NAME rollout.bench_command
           COMMAND $<TARGET_FILE:mixme_cli> bench --robot hopper --seconds 0.1 --threads 2)
  set_tests_properties(rollout.bench_command PROPERTIES
      LABELS rollout TIMEOUT 120 PASS_REGULAR_EXPRESSION "hopper +3x1 +3 +4 +2"
      ENVIRONMENT "MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
  if(MIXME_WITH_MPI AND MPIEXEC_EXECUTABLE)
    add_test(NAME rollout.bench_command_mpi
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --allow-run-as-root
                     --oversubscribe $<TARGET_FILE:mixme_cli> bench --mpi --robot hopper --seconds 0.1)
    set_tests_properties(rollout.bench_command_mpi PROPERTIES
        LABELS "rollout;mpi" TIMEOUT 120 PASS_REGULAR_EXPRESSION "hopper +2 +1 "
        ENVIRONMENT "MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
  endif()
endif()
