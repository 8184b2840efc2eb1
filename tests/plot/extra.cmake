# Plotting checks (python/mixme_plot.py, python/mixme_read.py) with Debian's python, which has
# matplotlib, pandas, h5py and numpy. MIXME_BIN lets the tests drive `mixme plot` / `mixme train`.
set(_mixme_python /usr/bin/python3)
execute_process(COMMAND ${_mixme_python} -c "import matplotlib, pandas, h5py, numpy, yaml"
                RESULT_VARIABLE _mixme_python_missing OUTPUT_QUIET ERROR_QUIET)
if(_mixme_python_missing)
  message(WARNING "${_mixme_python} lacks matplotlib/pandas/h5py/numpy/yaml: plot tests skipped")
else()
  add_test(NAME plot_python
           COMMAND ${_mixme_python} -m unittest discover -s ${CMAKE_CURRENT_LIST_DIR} -p "test_*.py")
  set_tests_properties(plot_python PROPERTIES LABELS plot TIMEOUT 300
                       ENVIRONMENT "MIXME_BIN=$<TARGET_FILE:mixme_cli>;MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
endif()
