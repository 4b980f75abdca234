# accel/ (test_accel): every accelerator against brute force, conservative culling, the
# SPD invariants, fat-ray prisms, auto's choice and the cone BVH's four-lane node test
# against the scalar one; Warnock (test_warnock) on its own.
ct_test(test_accel
  test_accel_equality.cpp
  test_accel_conservative.cpp
  test_spd_invariants.cpp
  test_fat_prism.cpp
  test_accel_choice.cpp
  test_cone_box_node.cpp)
ct_test(test_warnock test_warnock.cpp)
