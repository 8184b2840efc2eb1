# Plotting checks (python/mixme_plot.py, python/mixme_read.py) with Debian's python, which has
# matplotlib, pandas, h5py and numpy. MIXME_BIN lets the tests drive `mixme plot` / `mixme train`.
set(_mixme_python /usr/bin/python3)
execute_process(COMMAND ${_mixme_python} -c "import matplotlib, pandas, h5py, numpy, yaml"
                RESULT_VARIABLE _mixme_python_missing OUTPUT_QUIET ERROR_QUIET)
if(_mixme_python_missing)
  message(WARNING "${_mixme_python} lacks matplotlib/pandas/h5py/numpy/yaml: plot tests skipped")
else()
  # One ctest per test class (plot_python.<Class>), run side by side.
  include(${PROJECT_SOURCE_DIR}/cmake/MixmePythonTests.cmake)
  mixme_python_unittests(plot_python ${CMAKE_CURRENT_LIST_DIR}/test_plot.py LABELS plot TIMEOUT 300
      ENVIRONMENT "MIXME_BIN=$<TARGET_FILE:mixme_cli>;MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
endif()
