# Study report checks (python/mixme_study.py) with Debian's python, which has matplotlib,
# pandas, numpy and yaml. The tests build their own synthetic results folders in temporary
# directories; no mixme binary is needed. test_study.py: the main report (RESULTS.md);
# test_scaling.py: the scaling report (docs/SCALING.md).
set(_mixme_python /usr/bin/python3)
execute_process(COMMAND ${_mixme_python} -c "import matplotlib, pandas, numpy, yaml"
                RESULT_VARIABLE _mixme_study_python_missing OUTPUT_QUIET ERROR_QUIET)
if(_mixme_study_python_missing)
  message(WARNING "${_mixme_python} lacks matplotlib/pandas/numpy/yaml: study tests skipped")
else()
  add_test(NAME study_python
           COMMAND ${_mixme_python} -m unittest discover -s ${CMAKE_CURRENT_LIST_DIR}
                   -p "test_study.py")
  add_test(NAME study_scaling_python
           COMMAND ${_mixme_python} -m unittest discover -s ${CMAKE_CURRENT_LIST_DIR}
                   -p "test_scaling.py")
  set_tests_properties(study_python study_scaling_python PROPERTIES LABELS study TIMEOUT 600)
endif()
