# Study report checks (python/mixme_study/, pytest) with Debian's python, which has matplotlib,
# pandas, numpy and yaml. The tests build their own synthetic results folders in temporary
# directories; no mixme binary is needed. test_study.py: the main report (RESULTS.md);
# test_scaling.py: the scaling report (docs/SCALING.md); test_gradient.py: the gradient report
# (docs/PGA.md); test_budget.py: RESULTS.md's budget point.
include(${PROJECT_SOURCE_DIR}/cmake/MixmePythonTests.cmake)
mixme_python_lacks(_mixme_study_python_missing "study tests" matplotlib pandas numpy yaml pytest)
if(NOT _mixme_study_python_missing)
  # One ctest per test class (study_python.<Name>, study_scaling_python.<Name>,
  # study_gradient_python.<Name>, study_budget_python.<Name>).
  mixme_pytest_classes(study_python ${CMAKE_CURRENT_LIST_DIR}/test_study.py LABELS study)
  mixme_pytest_classes(study_scaling_python ${CMAKE_CURRENT_LIST_DIR}/test_scaling.py
                       LABELS study)
  mixme_pytest_classes(study_gradient_python ${CMAKE_CURRENT_LIST_DIR}/test_gradient.py
                       LABELS study)
  mixme_pytest_classes(study_budget_python ${CMAKE_CURRENT_LIST_DIR}/test_budget.py
                       LABELS study)
  # RESULTS.md, docs/SCALING.md and docs/PGA.md rebuilt from the committed results/ into a
  # temporary folder, byte for byte against the committed files (figures included)
  mixme_pytest_classes(study_committed_reports ${CMAKE_CURRENT_LIST_DIR}/test_committed_reports.py
                       LABELS study)
endif()
# A recorded paper-protocol unit of each robot rerun from its config.yaml (about a minute once
# all five robots are recorded: their CVTs): label "long", run by CI.
add_test(NAME StudyRepro.paper_protocol_each_robot
         COMMAND mixme_study_tests
                 --gtest_filter=StudyRepro.DISABLED_PaperProtocolUnitOfEachRobotRepeatsBitForBit
                 --gtest_also_run_disabled_tests)
set_tests_properties(StudyRepro.paper_protocol_each_robot PROPERTIES LABELS "study;long"
                     TIMEOUT 900 ENVIRONMENT "MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
