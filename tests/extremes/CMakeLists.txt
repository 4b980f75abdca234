# The extremes suite (issue 18, item 5): every test's CTest name starts with extremes_ and
# carries the label extremes (ctest -R extremes, or -L extremes). Spreads 1e-9 .. 1.4 rad,
# distances 1e-4 .. 1e7, grazing incidence down to 1e-7 rad, huge and tiny primitives side
# by side, Embree's float triangles beside the double test. The coverage kernels' own
# extremes stay in tests/unit/core/coverage/test_coverage_extremes.cpp; this suite adds the
# error curves against the same long-double oracle (printed for tools/bench/extremes.py),
# shadow cones, shading, mixed scales and ray precision.
add_executable(test_extremes
  ${PROJECT_SOURCE_DIR}/tests/unit/core/coverage/coverage_oracle.cpp
  ${PROJECT_SOURCE_DIR}/tests/unit/core/coverage/test_coverage_configs.cpp
  test_extremes_coverage_curves.cpp
  test_extremes_shadow_cones.cpp
  test_extremes_grazing_shading.cpp
  test_extremes_mixed_scales.cpp
  test_extremes_ray_precision.cpp)
target_link_libraries(test_extremes PRIVATE ct_shading GTest::gtest GTest::gtest_main)
gtest_discover_tests(test_extremes TEST_PREFIX extremes_ DISCOVERY_TIMEOUT 120
  PROPERTIES TIMEOUT 900 LABELS extremes)
