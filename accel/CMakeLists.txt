# accel/: everything that decides which primitives a cone must test: the Accel interface
# and its choice (accel.cpp), brute force (the oracle), the fat-ray prisms, Warnock's screen
# subdivision. embree/ is the Embree gateway, the only code that includes Embree: the BVH
# box queries (cone_bvh), fat-ray packets (embree_fatray) and the ray scene.
add_library(ct_accel STATIC
  accel.cpp
  brute_force.cpp
  fat_prism.cpp
  warnock.cpp
  embree/embree_device.cpp
  embree/embree_ray_scene.cpp
  embree/embree_fatray.cpp
  embree/embree_accel.cpp
  embree/cone_bvh.cpp)
target_link_libraries(ct_accel PUBLIC ct_core TBB::tbb PRIVATE embree)
