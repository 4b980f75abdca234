# The coverage kernels (coverage.h): sphere, plane and polygon, exact and approximate,
# with their masks; the AVX2 mask kernel is its own file, chosen at run time.
add_library(ct_coverage STATIC
  coverage_sphere.cpp
  coverage_plane.cpp
  coverage_polygon.cpp
  coverage_approx.cpp
  coverage_mask.cpp
  coverage_mask_avx2.cpp
  coverage_cap.cpp
  coverage_disk.cpp
  coverage_polygon_clip.cpp)
target_link_libraries(ct_coverage PUBLIC ct_base)
