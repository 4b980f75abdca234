# Benchmarks measure; they never run as tests.
add_executable(bench_coverage bench_coverage.cpp)
target_link_libraries(bench_coverage PRIVATE ct_coverage benchmark::benchmark)
