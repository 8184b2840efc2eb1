# mixme_python_lacks(VAR WHAT MODULE...): VAR is true, with a warning "/usr/bin/python3 lacks
# MODULE/...: WHAT skipped", unless Debian's python3 imports every MODULE; false otherwise.
function(mixme_python_lacks var what)
  string(REPLACE ";" ", " _imports "${ARGN}")
  execute_process(COMMAND /usr/bin/python3 -c "import ${_imports}"
                  RESULT_VARIABLE _missing OUTPUT_QUIET ERROR_QUIET)
  if(_missing)
    string(REPLACE ";" "/" _names "${ARGN}")
    message(WARNING "/usr/bin/python3 lacks ${_names}: ${what} skipped")
    set(${var} TRUE PARENT_SCOPE)
  else()
    set(${var} FALSE PARENT_SCOPE)
  endif()
endfunction()

# mixme_python_unittests(PREFIX FILE [LABELS l...] [ENVIRONMENT e...] [TIMEOUT s]): one ctest per
# unittest.TestCase class of FILE (a tests/*/test_*.py), named PREFIX.<Class>, so `ctest -j`
# runs the classes of one file side by side instead of one long process.
function(mixme_python_unittests prefix file)
  cmake_parse_arguments(ARG "" "TIMEOUT" "LABELS;ENVIRONMENT" ${ARGN})
  get_filename_component(_dir ${file} DIRECTORY)
  get_filename_component(_module ${file} NAME_WE)
  file(STRINGS ${file} _lines REGEX "^class [A-Za-z0-9_]+\\(unittest\\.TestCase\\)")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  foreach(_line ${_lines})
    string(REGEX REPLACE "^class ([A-Za-z0-9_]+)\\(.*" "\\1" _class "${_line}")
    add_test(NAME ${prefix}.${_class}
             COMMAND /usr/bin/python3 -m unittest ${_module}.${_class}
             WORKING_DIRECTORY ${_dir})
    set_tests_properties(${prefix}.${_class} PROPERTIES LABELS "${ARG_LABELS}"
                         TIMEOUT ${ARG_TIMEOUT} ENVIRONMENT "${ARG_ENVIRONMENT}")
  endforeach()
endfunction()

# mixme_pytest_classes(PREFIX FILE [LABELS l...] [ENVIRONMENT e...] [TIMEOUT s]): one ctest per
# pytest class `class Test<Name>` of FILE, named PREFIX.<Name>, run by Debian's python3 with
# python/ on PYTHONPATH. Each test's pytest folders (tmp_path) live under its own --basetemp
# in the build tree, so side-by-side tests never share or clean up each other's folders.
function(mixme_pytest_classes prefix file)
  cmake_parse_arguments(ARG "" "TIMEOUT" "LABELS;ENVIRONMENT" ${ARGN})
  file(STRINGS ${file} _lines REGEX "^class Test[A-Za-z0-9_]+[:(]")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/pytest)  # pytest creates only the last level
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  foreach(_line ${_lines})
    string(REGEX REPLACE "^class Test([A-Za-z0-9_]+).*" "\\1" _name "${_line}")
    set(_test ${prefix}.${_name})
    add_test(NAME ${_test}
             COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                     --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest/${_test}
                     ${file}::Test${_name})
    set(_env "PYTHONPATH=${PROJECT_SOURCE_DIR}/python" PYTHONDONTWRITEBYTECODE=1 ${ARG_ENVIRONMENT})
    set_tests_properties(${_test} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
                         ENVIRONMENT "${_env}")
  endforeach()
endfunction()
