// Cone vs infinite plane (two-sided): the quick in/out test and the exact coverage.
//
// The directions from the apex that reach the plane form the open hemisphere around m, the
// unit normal oriented from the apex towards the plane. Its boundary (the horizon) is a great
// circle at signed angular distance h from the axis, sin h = m.w / |m|, cos h = |m - (m.w) w| /
// |m|: from the axis component directly, so grazing planes (h ~ 1e-9) keep full relative
// precision.
// cap ∩ hemisphere is the segment of the cap beyond the chord at distance -h.
#include <algorithm>
#include <cmath>

#include "core/coverage/coverage_detail.h"

namespace ct {

using namespace coverage_detail;

namespace coverage_detail {

PlaneView view_plane(const ConeFrame& cone, const Vec3& point, const Vec3& normal) {
  PlaneView v;
  const double s = dot(normal, point - cone.apex);
  if (s == 0) {
    v.on_plane = true;
    return v;
  }
  const Vec3 m = cone.frame.to_local(s > 0 ? normal : -normal);
  v.mx = m.x, v.my = m.y, v.mz = m.z;
  v.mxy = std::sqrt(m.x * m.x + m.y * m.y);
  const double inv = 1.0 / std::sqrt(v.mxy * v.mxy + m.z * m.z);
  v.sin_h = m.z * inv, v.cos_h = v.mxy * inv;
  return v;
}

HorizonCut classify_plane(const ConeFrame& cone, const PlaneView& v) {
  const double p = cone.sin_a * v.cos_h, q = cone.cos_a * v.sin_h;  // sin(a +- h) = p +- q
  if (q - p >= 0) return HorizonCut::all_seen;                      // h >= a
  if (q + p <= 0) return HorizonCut::none_seen;                     // h <= -a
  return HorizonCut::partial;
}

namespace {

double plane_fraction_exact(const ConeFrame& cone, const PlaneView& v) {
  switch (classify_plane(cone, v)) {
    case HorizonCut::all_seen: return 1.0;
    case HorizonCut::none_seen: return 0.0;
    case HorizonCut::partial: break;
  }
  // Chord at delta = -h: half-angle atan2(sqrt(sin(a + h) sin(a - h)), -cos a sin h). Both
  // terms of sin(a +- h) = p +- q are ~a for thin cones, so their sum and difference keep
  // their precision relative to the cone.
  const double p = cone.sin_a * v.cos_h, q = cone.cos_a * v.sin_h;
  const double y = std::sqrt(std::max((p + q) * (p - q), 0.0));
  const double x = -q;
  const double t_a = tan2_half_from_versin(cone.versin_a);
  return std::min(1.0, std::max(0.0, cap_segment_from_chord(t_a, y, x) / cone.cap_area));
}

}  // namespace

// The horizon projects to the line p.e = -tan(h) / T in the tangent plane (e the direction
// of m's projection); the covered part is the disk on e's side of it.
TangentPoint plane_centroid(const ConeFrame& cone, const PlaneView& v) {
  if (!(v.mxy > 0)) return {};
  const DiskSegment seg = unit_disk_segment(-v.mz / (v.mxy * cone.tan_a));
  if (!(seg.area > 0)) return {};
  const double c = seg.moment / seg.area;
  return {c * v.mx / v.mxy, c * v.my / v.mxy};
}

}  // namespace coverage_detail

bool inout_plane(const ConeFrame& cone, const Vec3& point, const Vec3& normal) {
  // Seen iff h > -a, i.e. m.w > -sin a (the axis may point away from the plane while the
  // cone's rim still reaches it: the paper's "axis hit behind the origin" rejection is not
  // conservative for wide cones). Same s as view_plane, so "apex on the plane" agrees.
  const double s = dot(normal, point - cone.apex);
  if (s == 0) return false;
  const double mw = s > 0 ? dot(normal, cone.frame.w) : -dot(normal, cone.frame.w);
  return mw > -(cone.sin_a * (1.0 + 1e-9) + 1e-15);
}

Coverage coverage_plane(const ConeFrame& cone, const Vec3& point, const Vec3& normal, CoverageMethod method,
                        bool want_mask) {
  const PlaneView v = view_plane(cone, point, normal);
  Coverage out;
  if (v.on_plane) return out;
  if (!(cone.tan_a > 0)) {  // a ray: does the axis reach the plane?
    out.fraction = v.mz > 0 ? 1.0 : 0.0;
    out.mask = want_mask && out.fraction > 0 ? kFullMask : 0;
    return out;
  }
  if (method == CoverageMethod::approx) {
    out = plane_approx(cone, v);
  } else {
    out.fraction = plane_fraction_exact(cone, v);
    if (out.fraction > 0 && out.fraction < 1) {
      const TangentPoint c = plane_centroid(cone, v);
      out.cx = c.x, out.cy = c.y;
    }
  }
  if (want_mask) out.mask = mask_by_fraction(out.fraction, [&] { return plane_mask(cone, v); });
  return out;
}

}  // namespace ct
