find_package(benchmark REQUIRED)

# One program per file: bench/NAME_bench.cc -> mixme_bench_NAME. Each also gets a short
# smoke run in the test suite (label "bench"), so a broken benchmark fails CI.
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(_src ${_benches})
  get_filename_component(_name ${_src} NAME_WE)
  string(REGEX REPLACE "_bench$" "" _name ${_name})
  add_executable(mixme_bench_${_name} ${_src})
  target_link_libraries(mixme_bench_${_name} PRIVATE mixme::mixme benchmark::benchmark)
  target_compile_definitions(mixme_bench_${_name} PRIVATE MIXME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(mixme_bench_${_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  if(MIXME_BUILD_TESTS)
    add_test(NAME bench_smoke.${_name}
             COMMAND mixme_bench_${_name} --benchmark_min_time=0.001 --benchmark_filter=.)
    set_tests_properties(bench_smoke.${_name} PROPERTIES LABELS bench
                         ENVIRONMENT "MIXME_MODELS=${PROJECT_SOURCE_DIR}/models;MIXME_BENCH_SMOKE=1")
  endif()
endforeach()

# libtorch as the gradient benchmark's reference (gradients_bench.cc): optional, off by
# default so the normal build needs neither libtorch-dev nor its compile time.
target_link_libraries(mixme_bench_gradients PRIVATE Eigen3::Eigen)  # its Eigen variant
option(MIXME_BENCH_TORCH "Compare bench/gradients_bench.cc against libtorch (needs libtorch-dev)" OFF)
if(MIXME_BENCH_TORCH)
  find_package(Torch REQUIRED)
  target_link_libraries(mixme_bench_gradients PRIVATE ${TORCH_LIBRARIES})
  target_compile_definitions(mixme_bench_gradients PRIVATE MIXME_BENCH_TORCH=1)
endif()
