#include "accel/cone_box_node.h"

#include <atomic>

#include "accel/cone_box_node_avx2.h"

namespace ct {

ConeBoxQuery ConeBoxQuery::from(const ConeFrame& cone) {
  ConeBoxQuery q;
  q.cone = &cone;
  for (int i = 0; i < 3; ++i) {
    q.apex[i] = cone.apex[i];
    q.w[i] = cone.frame.w[i];
    q.abs_w[i] = std::fabs(cone.frame.w[i]);
  }
  q.tan_a = cone.tan_a;
  q.inv_cos_a = cone.inv_cos_a;
  q.z_near = cone.z_near;
  q.z_far = cone.z_far;
  q.t_start = cone.z_near > 0 ? cone.z_near : 0.0;
  return q;
}

unsigned cone_children_scalar(const ConeBoxQuery& q, const float (&lo)[3][4], const float (&hi)[3][4]) {
  unsigned touched = 0;
  for (int i = 0; i < 4; ++i) {
    const Vec3 l{lo[0][i], lo[1][i], lo[2][i]}, h{hi[0][i], hi[1][i], hi[2][i]};
    if (cone_may_touch_box(*q.cone, l, h)) touched |= 1u << i;
  }
  return touched;
}

unsigned cone_prims_scalar(const ConeBoxQuery& q, const Vec3* lo, const Vec3* hi, const uint32_t* prims, int count) {
  unsigned touched = 0;
  for (int i = 0; i < count; ++i)
    if (cone_may_touch_box(*q.cone, lo[prims[i]], hi[prims[i]])) touched |= 1u << i;
  return touched;
}

namespace {

int widest_lanes() {
#if defined(CT_AVX2_CONE_BOX)
  __builtin_cpu_init();  // in case this runs before the runtime's own initialisation
  if (__builtin_cpu_supports("avx2")) return 4;
#endif
  return 1;
}

std::atomic<int>& lanes_switch() {
  static std::atomic<int> lanes{widest_cone_box_lanes()};
  return lanes;
}

}  // namespace

int widest_cone_box_lanes() {
  static const int widest = widest_lanes();
  return widest;
}

bool use_cone_box_lanes(int lanes) {
  if (lanes != 1 && !(lanes == 4 && widest_cone_box_lanes() == 4)) return false;
  lanes_switch().store(lanes);
  return true;
}

ConeBoxTests cone_box_tests() {
  if (lanes_switch().load(std::memory_order_relaxed) == 4) return {&cone_children_avx2, &cone_prims_avx2};
  return {&cone_children_scalar, &cone_prims_scalar};
}

}  // namespace ct
