# accel/: everything that decides which primitives a cone must test. The Embree gateway
# (embree_*.cpp, cone_bvh.cpp) is the only code that includes Embree.
add_library(ct_accel STATIC
  accel.cpp
  brute_force.cpp
  embree_device.cpp
  embree_ray_scene.cpp
  embree_fatray.cpp
  fat_prism.cpp
  embree_accel.cpp
  cone_bvh.cpp
  warnock.cpp)
target_link_libraries(ct_accel PUBLIC ct_core TBB::tbb PRIVATE embree)
