# Study report checks (python/mixme_study/, pytest) with Debian's python, which has matplotlib,
# pandas, numpy and yaml. The tests build their own synthetic results folders in temporary
# directories; no mixme binary is needed. test_study.py: the main report (RESULTS.md);
# test_scaling.py: the scaling report (docs/SCALING.md).
set(_mixme_python /usr/bin/python3)
execute_process(COMMAND ${_mixme_python} -c "import matplotlib, pandas, numpy, yaml, pytest"
                RESULT_VARIABLE _mixme_study_python_missing OUTPUT_QUIET ERROR_QUIET)
if(_mixme_study_python_missing)
  message(WARNING "${_mixme_python} lacks matplotlib/pandas/numpy/yaml/pytest: study tests skipped")
else()
  # One ctest per test class (study_python.<Name>, study_scaling_python.<Name>).
  include(${PROJECT_SOURCE_DIR}/cmake/MixmePythonTests.cmake)
  mixme_pytest_classes(study_python ${CMAKE_CURRENT_LIST_DIR}/test_study.py LABELS study)
  mixme_pytest_classes(study_scaling_python ${CMAKE_CURRENT_LIST_DIR}/test_scaling.py
                       LABELS study)
endif()
