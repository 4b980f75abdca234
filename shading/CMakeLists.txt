# shading/: compositing, materials, lights, integrators, colour.
add_library(ct_shading STATIC composite.cpp phong.cpp integrator.cpp integrator_cone.cpp integrator_ray.cpp color_ocio.cpp)
target_link_libraries(ct_shading PUBLIC ct_accel ct_core TBB::tbb PRIVATE OpenColorIO::OpenColorIO)
