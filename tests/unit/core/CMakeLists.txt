# core/ (test_core): the camera and plane groups; geometry/ (ray and cone against one
# primitive, cone optics), image_io/ and util/ (atomic files). coverage/ and scene_io/ have their own.
ct_test(test_core
  test_camera.cpp
  test_plane_groups.cpp
  geometry/test_ray_intersect.cpp
  geometry/test_cone_hit.cpp
  geometry/test_cone_optics.cpp
  image_io/test_image_io.cpp
  util/test_atomic_file.cpp)

add_subdirectory(coverage)
add_subdirectory(scene_io)
