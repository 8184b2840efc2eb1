# A recorded paper-protocol unit of each robot rerun from its config.yaml (about a minute once
# all five robots are recorded: their CVTs): label "long", run by CI.
add_test(NAME StudyRepro.paper_protocol_each_robot
         COMMAND mixme_experiment_tests
                 --gtest_filter=StudyRepro.DISABLED_PaperProtocolUnitOfEachRobotRepeatsBitForBit
                 --gtest_also_run_disabled_tests)
set_tests_properties(StudyRepro.paper_protocol_each_robot PROPERTIES LABELS "experiment;long"
                     TIMEOUT 900 ENVIRONMENT "MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
