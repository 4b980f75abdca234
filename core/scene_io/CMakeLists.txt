# The scene loaders (scene_loaders.h): conetrace's JSON (json/), NFF (nff/) and meshes
# (mesh/, read through CGAL), with what they share: text positions and errors, range
# checks, polygon splitting and the tessellation of cylinders and cones.
add_library(ct_scene_io STATIC
  scene_load.cpp
  scene_io_text.cpp
  scene_ranges.cpp
  polygon_util.cpp
  tessellate.cpp
  json/json_reader.cpp
  json/scene_json.cpp
  json/scene_json_shapes.cpp
  nff/scene_nff.cpp
  mesh/mesh_io_cgal.cpp
  mesh/mesh_scan.cpp
  mesh/mesh_scene.cpp)
target_link_libraries(ct_scene_io PUBLIC ct_base PRIVATE CGAL::CGAL)
