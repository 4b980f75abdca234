// Conservative cone-vs-box test for culling: false only if no point of the box lies inside
// the cone between its near and far depths. Two cheap tests, both conservative:
//  - the box's bounding sphere against the paper's sphere test (SEP > T tan A + R / cos A
//    is a miss), which is tight for wide cones;
//  - the box grown by the cone's radius at the box's far depth, against the axis (a slab
//    test): any point p of the cone lies within z_p tan A of the axis point at depth z_p,
//    so if p is in the box, that axis point is in the grown box. Tight for thin cones.
#pragma once

#include <cmath>
#include <utility>

#include "core/cone.h"

namespace ct {

// Relative slack against rounding: culling may keep a few more candidates, never fewer.
constexpr double kCullSlack = 1e-9;

inline bool cone_may_touch_box(const ConeFrame& c, const Vec3& lo, const Vec3& hi) {
  const Vec3 centre = (lo + hi) * 0.5, half = (hi - lo) * 0.5;
  const Vec3& w = c.frame.w;
  const Vec3 oc = centre - c.apex;
  const double zc = dot(oc, w);
  const double ze = std::fabs(w.x) * half.x + std::fabs(w.y) * half.y + std::fabs(w.z) * half.z;
  const double scale = length(oc) + length(half);
  const double slack = kCullSlack * scale;
  const double zmax = zc + ze + slack, zmin = zc - ze - slack;
  if (zmax < c.z_near || zmin > c.z_far || zmax < 0) return false;

  const double r = length(half);
  if (length_squared(oc) > r * r) {
    const double sep = length(oc - w * zc);
    if (sep > zc * c.tan_a + r * c.inv_cos_a + slack) return false;
  }

  const double rho = zmax * c.tan_a * (1 + kCullSlack) + slack;
  double t0 = (c.z_near > 0 ? c.z_near : 0.0) - slack, t1 = c.z_far;
  for (int i = 0; i < 3; ++i) {
    const double o = c.apex[i], d = w[i];
    const double a = lo[i] - rho, b = hi[i] + rho;
    if (d == 0) {
      if (o < a || o > b) return false;
      continue;
    }
    double ta = (a - o) / d, tb = (b - o) / d;
    if (ta > tb) std::swap(ta, tb);
    // Plain comparisons, not std::fmin/fmax: those are library calls without -ffast-math,
    // and every value here is finite or +-inf (never NaN: d != 0).
    t0 = ta > t0 ? ta : t0;
    t1 = tb < t1 ? tb : t1;
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace ct
