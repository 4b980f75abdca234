# Benchmarks measure; they never run as tests.
add_executable(bench_coverage bench_coverage.cpp)
target_link_libraries(bench_coverage PRIVATE ct_coverage benchmark::benchmark)
add_executable(bench_culling bench_culling.cpp)
target_link_libraries(bench_culling PRIVATE ct_accel benchmark::benchmark)
target_compile_definitions(bench_culling PRIVATE CT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
