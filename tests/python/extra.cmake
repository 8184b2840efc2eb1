# The `import mixme` tests (pytest, Debian python3-pytest) and the Python example, run against
# the package assembled in <build>/python. Label "python".
if(MIXME_BUILD_PYTHON AND TARGET mixme_python)
  set(_mixme_py_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1"
      "MIXME_BIN=$<TARGET_FILE:mixme_cli>;MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
  foreach(_file env evaluator algorithm runs api problem particles pga)
    add_test(NAME python.${_file}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_LIST_DIR}/test_${_file}.py)
    set_tests_properties(python.${_file} PROPERTIES LABELS python TIMEOUT 600
                         ENVIRONMENT "${_mixme_py_env}")
  endforeach()
  add_test(NAME python.example
           COMMAND ${CMAKE_COMMAND} -E env ${Python3_EXECUTABLE}
                   ${PROJECT_SOURCE_DIR}/examples/python/train_hopper.py --iterations 5
                   --batch-size 32)
  set_tests_properties(python.example PROPERTIES LABELS python TIMEOUT 600
                       ENVIRONMENT "${_mixme_py_env}"
                       PASS_REGULAR_EXPRESSION "equal: True")
  # A problem of your own: a pure-Python environment, TeamEvaluator, save, load, resume.
  add_test(NAME python.example_own_problem
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/own_problem.py
                   --iterations 4 --batch-size 16 --envs 4)
  set_tests_properties(python.example_own_problem PROPERTIES LABELS python TIMEOUT 600
                       ENVIRONMENT "${_mixme_py_env}"
                       PASS_REGULAR_EXPRESSION "equals the uninterrupted one: True")
  # A short smoke run of the Python benchmark (bench/python_evaluator_bench.py), not timed.
  add_test(NAME python.bench_smoke
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/python_evaluator_bench.py
                   --mixme $<TARGET_FILE:mixme_cli> --robot hopper --rounds 1 --seconds 0.2
                   --episode-length 20 --hidden 8)
  set_tests_properties(python.bench_smoke PROPERTIES LABELS "python;bench" TIMEOUT 300
                       ENVIRONMENT "${_mixme_py_env}" PASS_REGULAR_EXPRESSION "ratio")
endif()
