# libFuzzer programs of the readers that take user files (-DMIXME_FUZZ=ON, clang only):
# mixme_fuzz_config, mixme_fuzz_checkpoint, mixme_fuzz_metrics. scripts/fuzz.sh runs them.
foreach(_reader config checkpoint metrics)
  add_executable(mixme_fuzz_${_reader} ${CMAKE_CURRENT_SOURCE_DIR}/${_reader}_fuzzer.cc)
  target_link_libraries(mixme_fuzz_${_reader} PRIVATE mixme_experiment)
  target_link_options(mixme_fuzz_${_reader} PRIVATE -fsanitize=fuzzer)
  set_target_properties(mixme_fuzz_${_reader} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                        ${PROJECT_BINARY_DIR}/fuzz)
endforeach()
