# End-to-end runs of the mixme command (tests/cli/e2e.sh <case>), label "cli".
set(_mixme_e2e_cases train_sphere paper_example no_clobber unknown_env envs resume interrupt
    eval robot pga omni sweep seeds bad_inputs every_robot reset_states correct)
foreach(_case ${_mixme_e2e_cases})
  add_test(NAME cli.${_case}
           COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/e2e.sh $<TARGET_FILE:mixme_cli>
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/cli_e2e ${_case})
  set_tests_properties(cli.${_case} PROPERTIES LABELS cli TIMEOUT 120
                       ENVIRONMENT "MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
endforeach()
# Every robot x partition x method through the CLI and a config file: about a minute, "long".
set_tests_properties(cli.every_robot PROPERTIES LABELS "cli;long" TIMEOUT 600)
if(MIXME_WITH_MPI AND MPIEXEC_EXECUTABLE)
  add_test(NAME cli.mpi_train
           COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/e2e.sh $<TARGET_FILE:mixme_cli>
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/cli_e2e mpi_train)
  set_tests_properties(cli.mpi_train PROPERTIES LABELS "cli;mpi" TIMEOUT 180
                       ENVIRONMENT "MIXME_MODELS=${PROJECT_SOURCE_DIR}/models;MIXME_MPIEXEC=${MPIEXEC_EXECUTABLE}")
endif()

# `mixme study` end to end (tests/cli/study.sh <case>), label "study".
foreach(_case run slurm)
  add_test(NAME cli.study_${_case}
           COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/study.sh $<TARGET_FILE:mixme_cli>
                   ${PROJECT_BINARY_DIR}/cli_study ${_case})
  set_tests_properties(cli.study_${_case} PROPERTIES LABELS "cli;study" TIMEOUT 300
                       ENVIRONMENT "MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
endforeach()
if(MIXME_WITH_MPI AND MPIEXEC_EXECUTABLE)
  add_test(NAME cli.study_mpi
           COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/study.sh $<TARGET_FILE:mixme_cli>
                   ${PROJECT_BINARY_DIR}/cli_study mpi)
  set_tests_properties(cli.study_mpi PROPERTIES LABELS "cli;study;mpi" TIMEOUT 300
                       ENVIRONMENT "MIXME_MODELS=${PROJECT_SOURCE_DIR}/models;MIXME_MPIEXEC=${MPIEXEC_EXECUTABLE}")
endif()
