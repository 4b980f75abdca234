# core/: math, cones, coverage kernels, shapes, scene model and loaders, camera, film,
# image I/O, stats. No Embree here.

add_library(ct_base STATIC source_loc.cpp scene.cpp)
target_include_directories(ct_base PUBLIC ${PROJECT_SOURCE_DIR})

add_library(ct_coverage STATIC
  coverage_sphere.cpp
  coverage_plane.cpp
  coverage_polygon.cpp
  coverage_approx.cpp
  coverage_mask.cpp)
target_link_libraries(ct_coverage PUBLIC ct_base)

add_library(ct_scene_io STATIC
  json_reader.cpp
  scene_json.cpp
  scene_nff.cpp
  mesh_io_cgal.cpp
  tessellate.cpp
  scene_load.cpp)
target_link_libraries(ct_scene_io PUBLIC ct_base PRIVATE CGAL::CGAL)

add_library(ct_core STATIC
  camera.cpp
  cone_hit.cpp
  film.cpp
  image_io_oiio.cpp
  stats.cpp)
target_link_libraries(ct_core PUBLIC ct_base ct_coverage ct_scene_io
  PRIVATE OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
