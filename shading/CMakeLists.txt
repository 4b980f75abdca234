# shading/: compositing, materials, lights, integrators, colour.
add_library(ct_shading STATIC
  composite.cpp
  list_end.cpp
  merge_index.cpp
  phong.cpp
  texture.cpp
  light_sample.cpp
  shadow_rays.cpp
  strata_pairing.cpp
  shadow_cones.cpp
  ambient.cpp
  ambient_cones.cpp
  render_counters.cpp
  cone_tracer.cpp
  tile_loop.cpp
  deep_samples.cpp
  driver_choice.cpp
  integrator.cpp
  integrator_cone.cpp
  integrator_hybrid.cpp
  integrator_ray.cpp
  integrator_warnock.cpp
  color_ocio.cpp)
target_link_libraries(ct_shading PUBLIC ct_accel ct_core TBB::tbb PRIVATE OpenColorIO::OpenColorIO)
target_compile_definitions(ct_shading PRIVATE CT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The shipped OCIO config goes beside the binaries: build/share/conetrace/ocio/.
configure_file(ocio/config.ocio ${CMAKE_BINARY_DIR}/share/conetrace/ocio/config.ocio COPYONLY)
