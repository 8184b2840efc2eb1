# The benchmark functions and the variation operators have AVX-512, AVX2 and baseline copies
# chosen at run time; each copy must give the bits of the scalar reference. The default run
# takes the widest copy this CPU has; these runs force the narrower ones
# (MIXME_NO_AVX512=1 caps at AVX2, MIXME_NO_AVX2=1 forces the baseline), and the golden
# test under each checks whole runs (benchmark tasks and robots) against golden.tsv.
foreach(_level no_avx512 no_avx2)
  string(TOUPPER "MIXME_${_level}=1" _env)
  add_test(NAME benchmarks.${_level} COMMAND mixme_benchmarks_tests)
  add_test(NAME variation.${_level} COMMAND mixme_variation_tests)
  add_test(NAME golden.${_level} COMMAND mixme_experiment_tests --gtest_filter=Golden.*)
  set_tests_properties(benchmarks.${_level} variation.${_level} PROPERTIES
                       LABELS simd ENVIRONMENT "${_env};MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
  # Whole runs under each narrower copy: about a minute each, label "long" (CI runs them;
  # the default suite keeps the bit-level kernel checks above and Golden.* at full width).
  set_tests_properties(golden.${_level} PROPERTIES
                       LABELS "simd;long" ENVIRONMENT "${_env};MIXME_MODELS=${PROJECT_SOURCE_DIR}/models")
endforeach()
