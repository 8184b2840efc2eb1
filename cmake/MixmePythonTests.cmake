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
