# core/: math, cones, coverage kernels, shapes, scene model and loaders, camera, film,
# image I/O, stats. No Embree here.

add_library(ct_base STATIC source_loc.cpp scene.cpp plane_groups.cpp resource_limits.cpp)
target_include_directories(ct_base PUBLIC ${PROJECT_SOURCE_DIR})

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

add_library(ct_scene_io STATIC
  json_reader.cpp
  scene_json.cpp
  scene_json_shapes.cpp
  scene_nff.cpp
  scene_io_text.cpp
  polygon_util.cpp
  mesh_io_cgal.cpp
  mesh_scan.cpp
  mesh_scene.cpp
  tessellate.cpp
  scene_load.cpp
  scene_ranges.cpp)
target_link_libraries(ct_scene_io PUBLIC ct_base PRIVATE CGAL::CGAL)

add_library(ct_core STATIC
  camera.cpp
  cone_hit.cpp
  surface_visibility.cpp
  ray_intersect.cpp
  film.cpp
  image_io_oiio.cpp
  atomic_file.cpp
  stats.cpp
  progress.cpp)
target_link_libraries(ct_core PUBLIC ct_base ct_coverage ct_scene_io
  PRIVATE PkgConfig::OpenImageIO)
