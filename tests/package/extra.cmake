# The installed C++ package: install into a temporary prefix, build a consumer with
# find_package(mixme), run it (tests/package/consumer_test.cmake). Label "package".
set(_mixme_package_python "")
if(MIXME_BUILD_PYTHON AND TARGET mixme_python)
  set(_mixme_package_python -DPYTHON=${Python3_EXECUTABLE} -DPYTHON_DIR=${MIXME_PYTHON_INSTALL_DIR})
endif()
add_test(NAME package.consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} ${_mixme_package_python}
                 -DSOURCE_DIR=${CMAKE_CURRENT_LIST_DIR} -P ${CMAKE_CURRENT_LIST_DIR}/consumer_test.cmake)
set_tests_properties(package.consumer PROPERTIES LABELS "package;long" TIMEOUT 600
                     PASS_REGULAR_EXPRESSION "package test ok")
