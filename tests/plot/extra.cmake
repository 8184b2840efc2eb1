# Plotting checks (python/mixme_plot.py, python/mixme_read.py) with Debian's python, which has
# matplotlib, pandas, h5py and numpy. MIXME_BIN lets the tests drive `mixme plot` / `mixme train`.
include(${PROJECT_SOURCE_DIR}/cmake/MixmePythonTests.cmake)
mixme_python_lacks(_mixme_python_missing "plot tests" matplotlib pandas h5py numpy yaml)
if(NOT _mixme_python_missing)
  # One ctest per test class (plot_python.<Class>), run side by side.
  mixme_python_unittests(plot_python ${CMAKE_CURRENT_LIST_DIR}/test_plot.py LABELS plot TIMEOUT 300
      ENVIRONMENT "MIXME_BIN=$<TARGET_FILE:mixme_cli>;MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
endif()
