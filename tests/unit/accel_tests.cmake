ct_test(test_accel
  test_accel_equality.cpp
  test_accel_conservative.cpp
  test_spd_invariants.cpp
  test_fat_prism.cpp
  test_accel_choice.cpp)
