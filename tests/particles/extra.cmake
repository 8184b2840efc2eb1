# simple_spread through the experiment library (config, make_task, training; the tests in
# tests/particles/experiment/) and the mixme command end to end on it (tests/cli/particles.sh
# <case>), label "particles".
file(GLOB _particle_experiment_sources CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_LIST_DIR}/experiment/*_test.cc)
add_executable(mixme_particles_experiment_tests ${_particle_experiment_sources}
               ${CMAKE_CURRENT_SOURCE_DIR}/support/test_main.cc)
target_link_libraries(mixme_particles_experiment_tests PRIVATE mixme_experiment GTest::gtest
                      GTest::gmock)
target_compile_definitions(mixme_particles_experiment_tests PRIVATE
    MIXME_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MIXME_BINARY_DIR="${PROJECT_BINARY_DIR}")
gtest_discover_tests(mixme_particles_experiment_tests DISCOVERY_MODE PRE_TEST
                     PROPERTIES LABELS particles
                     ENVIRONMENT "MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")

set(_particle_cli_cases envs train_every_method config_file eval_resume reset_states bad_inputs
    determinism bench study)
foreach(_case ${_particle_cli_cases})
  add_test(NAME cli.particles_${_case}
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/particles.sh $<TARGET_FILE:mixme_cli>
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/cli_particles ${_case})
  set_tests_properties(cli.particles_${_case} PROPERTIES LABELS "cli;particles" TIMEOUT 300
                       ENVIRONMENT "MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
endforeach()
