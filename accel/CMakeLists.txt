# accel/: everything that decides which primitives a cone must test: the Accel interface
# and its choice (accel.cpp), brute force (the oracle), the fat-ray prisms, Warnock's screen
# subdivision, the cone-vs-box tests (cone_box.h, and cone_box_node for a BVH node's four
# children at once). embree/ is the Embree gateway, the only code that includes Embree: the BVH
# box queries (cone_bvh), fat-ray packets (embree_fatray) and the ray scene.
add_library(ct_accel STATIC
  accel.cpp
  brute_force.cpp
  cone_box_node.cpp
  cone_box_node_avx2.cpp
  fat_prism.cpp
  warnock.cpp
  embree/embree_device.cpp
  embree/embree_ray_scene.cpp
  embree/embree_fatray.cpp
  embree/embree_accel.cpp
  embree/cone_bvh.cpp)
target_link_libraries(ct_accel PUBLIC ct_core TBB::tbb PRIVATE embree)
# The four-lane node test of the cone BVH: the one file built for AVX2 (cone_box_node.cpp
# hands it out only where the CPU has AVX2; no FMA, so the lanes round as the scalar test).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  set_source_files_properties(cone_box_node_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma;-ffp-contract=off")
  target_compile_definitions(ct_accel PRIVATE CT_AVX2_CONE_BOX)
endif()
