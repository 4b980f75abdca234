# The coverage kernels (core/coverage/): against an independent oracle (coverage_oracle.*),
# at the extremes, masks, quick in/out tests, and the kernels' building blocks.
ct_test(test_coverage
  coverage_oracle.cpp
  test_coverage_configs.cpp
  test_coverage_oracle.cpp
  test_coverage_sphere.cpp
  test_coverage_plane.cpp
  test_coverage_polygon.cpp
  test_coverage_kernels.cpp
  test_coverage_mask.cpp
  test_coverage_inout.cpp
  test_coverage_extremes.cpp)
