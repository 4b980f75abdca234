# Coverage kernels (core/coverage_*.cpp): against an independent oracle (coverage_oracle.*),
# at the extremes, masks, quick in/out tests, and the kernels' building blocks.
ct_test(test_coverage
  ${CMAKE_CURRENT_LIST_DIR}/coverage_oracle.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_coverage_configs.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_coverage_oracle.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_coverage_sphere.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_coverage_plane.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_coverage_polygon.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_coverage_kernels.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_coverage_mask.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_coverage_inout.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_coverage_extremes.cpp)
