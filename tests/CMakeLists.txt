find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per component: tests/NAME/*_test.cc -> mixme_NAME_tests, linked to
# mixme_NAME (and, through it, everything it depends on). A tests/NAME/extra.cmake, if
# present, adds further tests (e.g. MPI jobs or CLI end-to-end runs). tests/support holds
# shared helpers (no tests of its own).
file(GLOB _test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_dir ${_test_dirs})
  if(IS_DIRECTORY ${_dir})
    get_filename_component(_name ${_dir} NAME)
    file(GLOB _sources CONFIGURE_DEPENDS ${_dir}/*_test.cc)
    if(_sources AND TARGET mixme_${_name})
      # support/test_main.cc gives every test process its own temp and cache folder.
      add_executable(mixme_${_name}_tests ${_sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_main.cc)
      target_link_libraries(mixme_${_name}_tests PRIVATE mixme_${_name} GTest::gtest GTest::gmock)
      target_compile_definitions(mixme_${_name}_tests PRIVATE
          MIXME_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MIXME_BINARY_DIR="${PROJECT_BINARY_DIR}")
      gtest_discover_tests(mixme_${_name}_tests DISCOVERY_MODE PRE_TEST
                           PROPERTIES LABELS ${_name} ENVIRONMENT "MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
    endif()
    if(EXISTS ${_dir}/extra.cmake)
      include(${_dir}/extra.cmake)
    endif()
  endif()
endforeach()
