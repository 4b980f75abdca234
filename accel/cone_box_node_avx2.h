// The four-lane box tests (AVX2), in a file of its own compiled with -mavx2 (accel/CMakeLists.txt,
// on x86-64; elsewhere a stub). Nothing else is built for AVX2, and cone_box_node.cpp hands
// it out only after asking the CPU.
#pragma once

#include "accel/cone_box_node.h"

namespace ct {

unsigned cone_children_avx2(const ConeBoxQuery& q, const float (&lo)[3][4], const float (&hi)[3][4]);
unsigned cone_prims_avx2(const ConeBoxQuery& q, const Vec3* lo, const Vec3* hi, const uint32_t* prims, int count);

}  // namespace ct
