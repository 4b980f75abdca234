# accel/: everything that decides which primitives a cone must test.
add_library(ct_accel STATIC accel.cpp brute_force.cpp)
target_link_libraries(ct_accel PUBLIC ct_core TBB::tbb)
