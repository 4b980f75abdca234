// The cone BVH's box tests four boxes at a time: cone_may_touch_box (cone_box.h) against
// the four child boxes of a node, and against four primitives' boxes from the leaves the
// traversal reaches. Four lanes of double (AVX2, cone_box_node_avx2.cpp) where the CPU has
// them, else the scalar test box by box; both give the same bits, because each lane does
// the scalar test's IEEE operations in its order (no FMA, cone_box_node_avx2.cpp).
#pragma once

#include <cstdint>

#include "accel/cone_box.h"

namespace ct {

// What the node test needs of one cone, computed once per traversal rather than per box.
struct ConeBoxQuery {
  const ConeFrame* cone;  // for the scalar path
  double apex[3], w[3], abs_w[3];
  double tan_a, inv_cos_a, z_near, z_far;
  double t_start;  // the slab test's entry depth before the slack: max(z_near, 0)

  static ConeBoxQuery from(const ConeFrame& cone);
};

// Bit i set iff cone_may_touch_box(cone, child i's box); lo[axis][i], hi[axis][i] as the
// BVH node stores them (an empty child's bit means nothing: the caller skips it).
using ConeChildTest = unsigned (*)(const ConeBoxQuery& q, const float (&lo)[3][4], const float (&hi)[3][4]);
// Bit i set iff cone_may_touch_box(cone, lo[prims[i]], hi[prims[i]]), for i < count (1 to 4).
using ConePrimTest = unsigned (*)(const ConeBoxQuery& q, const Vec3* lo, const Vec3* hi, const uint32_t* prims,
                                  int count);

struct ConeBoxTests {
  ConeChildTest children;
  ConePrimTest prims;
};

// The tests in use (four lanes where the CPU has AVX2); read them once per traversal.
ConeBoxTests cone_box_tests();

// Lanes of the widest tests this build and CPU have: 4 (AVX2) or 1 (scalar).
int widest_cone_box_lanes();
// Selects the 1- or 4-lane tests (tests compare them); false if the CPU lacks them.
bool use_cone_box_lanes(int lanes);

// The scalar tests, box by box (the one-lane path).
unsigned cone_children_scalar(const ConeBoxQuery& q, const float (&lo)[3][4], const float (&hi)[3][4]);
unsigned cone_prims_scalar(const ConeBoxQuery& q, const Vec3* lo, const Vec3* hi, const uint32_t* prims, int count);

}  // namespace ct
