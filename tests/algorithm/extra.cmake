# The loop tests run MAP-Elites on the in-process benchmark tasks.
target_link_libraries(mixme_algorithm_tests PRIVATE mixme_benchmarks)
