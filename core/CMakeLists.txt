# core/: what every part of the renderer shares, one CMake library per folder, each
# depending only on those listed before it. No Embree here.
#   core/util       ct_util      resource limits, timing and memory readings, progress, atomic files
#   core/           ct_base      vectors, cones, the scene model, source locations, camera, film, deep samples
#   core/coverage   ct_coverage  the coverage kernels: a cone's fraction covered by a shape, and its mask
#   core/geometry   ct_geometry  cone and ray against one primitive: in/out test, hit, visibility
#   core/scene_io   ct_scene_io  the loaders: JSON, NFF, meshes (CGAL), tessellation, range checks
#   core/image_io   ct_image_io  writing the film (OpenImageIO's gateway) and deep images (OpenEXR's)
# ct_core is all of them.

add_subdirectory(util)

add_library(ct_base STATIC source_loc.cpp scene.cpp plane_groups.cpp camera.cpp film.cpp deep_image.cpp)
target_include_directories(ct_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ct_base PUBLIC ct_util)

add_subdirectory(coverage)
add_subdirectory(geometry)
add_subdirectory(scene_io)
add_subdirectory(image_io)

add_library(ct_core INTERFACE)
target_link_libraries(ct_core INTERFACE ct_base ct_util ct_coverage ct_geometry ct_scene_io ct_image_io)
