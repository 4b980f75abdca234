// The cone BVH's node test: cone_may_touch_box (cone_box.h) against the four child boxes
// of a node at once. Four lanes of double (AVX2, cone_box_node_avx2.cpp) where the CPU has
// them, else the scalar test child by child; both give the same bits, because each lane
// does the scalar test's IEEE operations in its order (no FMA, cone_box_node_avx2.cpp).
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

// The test in use (four lanes where the CPU has AVX2); read it once per traversal.
ConeChildTest cone_child_test();

// Lanes of the widest test this build and CPU have: 4 (AVX2) or 1 (scalar).
int widest_cone_child_lanes();
// Selects the 1- or 4-lane test (tests compare them); false if the CPU lacks it.
bool use_cone_child_lanes(int lanes);

unsigned cone_children_scalar(const ConeBoxQuery& q, const float (&lo)[3][4], const float (&hi)[3][4]);

}  // namespace ct
