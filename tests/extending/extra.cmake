# The test-only robot, operator and descriptor (docs/EXTENDING.md's worked examples), compiled only into
# this program with the generic suites that must cover them: a stale step of the guide fails
# here. Linked like a program of the user's own, against the library.
file(GLOB _extending_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*.cc)
add_executable(mixme_extending_tests ${_extending_sources}
               ${CMAKE_CURRENT_SOURCE_DIR}/robots/robot_properties_test.cc
               ${CMAKE_CURRENT_SOURCE_DIR}/robots/descriptor_test.cc
               ${CMAKE_CURRENT_SOURCE_DIR}/emitter/operator_table_test.cc
               ${CMAKE_CURRENT_SOURCE_DIR}/support/test_main.cc)
target_include_directories(mixme_extending_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/robots)
target_link_libraries(mixme_extending_tests PRIVATE mixme_experiment GTest::gtest GTest::gmock)
target_compile_definitions(mixme_extending_tests PRIVATE
    MIXME_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MIXME_BINARY_DIR="${PROJECT_BINARY_DIR}")
# The generic suites over the built-in robots already run in mixme_robots_tests: here only
# their instances of the test-only parts, every descriptor test (each entry on each robot)
# and the operator table's own checks.
gtest_discover_tests(mixme_extending_tests DISCOVERY_MODE PRE_TEST
                     TEST_PREFIX "extending."
                     TEST_FILTER "Extending*:DescriptorTest.*:*tiny*:OperatorTable.*:Table/EveryOperator.*uniform"
                     PROPERTIES LABELS extending ENVIRONMENT "MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
