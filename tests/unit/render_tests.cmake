ct_test(test_render
  test_render_alpha.cpp
  test_render_determinism.cpp
  test_render_surface_merge.cpp
  test_render_list_end.cpp
  test_render_numeric.cpp)
