# shading/: hit lists, compositing, the list's end, textures, lights and shadow cones
# against closed forms, ray mode's strata pairing (test_shading), and whole
# renders (test_render: alpha, determinism, surface merges, the list's end, numeric
# extremes, materials, shadows and reflections against closed forms and ray mode, deep
# output).
ct_test(test_shading
  test_composite.cpp
  test_surface_merge.cpp
  test_list_end.cpp
  test_texture.cpp
  test_light_sample.cpp
  test_shadow_cones.cpp
  test_strata_pairing.cpp)
ct_test(test_render
  test_render_alpha.cpp
  test_render_determinism.cpp
  test_render_surface_merge.cpp
  test_render_list_end.cpp
  test_render_numeric.cpp
  test_render_materials.cpp
  test_render_deep.cpp
  test_render_shadows.cpp
  test_render_ambient.cpp
  test_render_reflections.cpp
  test_render_refractions.cpp
  test_render_hybrid.cpp
  test_driver_choice.cpp)
