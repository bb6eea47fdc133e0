# @brief Benchmarks (Google Benchmark). Run them under xvfb-run -a when they render.
if(POMESEG_BUILD_GUI)
  set(CMAKE_AUTOMOC ON)
  add_executable(pomeseg-bench-view widgets/point_cloud_view_bench.cpp)
  target_link_libraries(pomeseg-bench-view PRIVATE pomeseg::widgets benchmark::benchmark)
  pomeseg_target_defaults(pomeseg-bench-view)
  if(POMESEG_BUILD_TESTS)
    # Not a timing test: only proves the benchmark still runs (one short repetition per case).
    add_test(NAME bench_view_smoke COMMAND pomeseg-bench-view --benchmark_filter=/100000 --benchmark_min_time=0.01)
    set_tests_properties(bench_view_smoke PROPERTIES LABELS "gui;bench" ENVIRONMENT "${POMESEG_TEST_ENVIRONMENT}" TIMEOUT 300)
  endif()
endif()
