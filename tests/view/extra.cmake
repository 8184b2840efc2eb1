# The archive explorer in headless Chromium (tests/view/browser_test.sh <case>), label "browser".
foreach(_case hopper halfcheetah4096 particles study)
  add_test(NAME view.browser_${_case}
           COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/browser_test.sh $<TARGET_FILE:mixme_cli>
                   ${PROJECT_BINARY_DIR}/view_browser ${_case})
  set_tests_properties(view.browser_${_case} PROPERTIES LABELS "browser;view" TIMEOUT 300
                       SKIP_RETURN_CODE 77
                       ENVIRONMENT "MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
endforeach()

# mixme.view from Python (label "python;view"): the same page as the CLI's.
if(MIXME_BUILD_PYTHON AND TARGET mixme_python)
  add_test(NAME view.python
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_LIST_DIR}/test_view.py)
  set_tests_properties(view.python PROPERTIES LABELS "python;view" TIMEOUT 300
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;MIXME_BIN=$<TARGET_FILE:mixme_cli>;MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
endif()

# `mixme view` / `mixme study view` on bad input (label "cli;view").
add_test(NAME view.cli COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/cli_test.sh $<TARGET_FILE:mixme_cli>)
set_tests_properties(view.cli PROPERTIES LABELS "cli;view" TIMEOUT 120
                     ENVIRONMENT "MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
