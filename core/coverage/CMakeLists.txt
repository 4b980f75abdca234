# The coverage kernels (coverage.h): sphere, plane and polygon, exact and approximate,
# with their masks; the AVX2 mask builders are their own file, chosen at run time.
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
# The four-lane mask builders: the one file built for AVX2 (coverage_mask.cpp calls it only
# where the CPU has AVX2; no FMA, so the lanes round as the scalar tests do).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  set_source_files_properties(coverage_mask_avx2.cpp PROPERTIES COMPILE_OPTIONS -mavx2)
  target_compile_definitions(ct_coverage PRIVATE CT_AVX2_MASKS)
endif()
