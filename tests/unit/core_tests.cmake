ct_test(test_core
  test_camera.cpp
  test_ray_intersect.cpp
  test_composite.cpp
  test_plane_groups.cpp
  test_surface_merge.cpp
  test_cone_hit.cpp
  test_image_io.cpp)
