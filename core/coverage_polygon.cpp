// Cone vs planar polygon: the quick in/out test and the exact coverage by fan decomposition.
//
// In normalized tangent coordinates the cap is the unit disk and the polygon's great-circle
// edges are straight (gnomonic projection). polygon ∩ cap = signed sum over edges (p, q) of
// (triangle O p q) ∩ disk, each measured in solid angle, which makes the method exact for
// convex and non-convex polygons of either winding. Each edge splits where it crosses the
// unit circle: a piece inside contributes the spherical triangle (axis, P, Q),
//   E = 2 atan(T^2 (P x Q) / (|B||C| + |B| + |C| + 1 + T^2 P.Q)),  B = (T P, 1), C = (T Q, 1)
// (Van Oosterom-Strackee with one vertex on the axis: the denominator is >= 3, no branch, and
// E ~ T^2 |P x Q| / 2 keeps its relative precision at T = 1e-9); a piece outside contributes
// the cap sector, versin_a times its signed azimuth sweep. Sums are kept divided by versin_a.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/coverage_detail.h"

namespace ct {

using namespace coverage_detail;

namespace coverage_detail {
namespace {

struct FanAccumulator {
  double t2;  // tan^2 a
  double inv_versin, inv_cos;
  FanSum sum;

  void sector(const FanPoint& u, const FanPoint& v) {
    const double angle = std::atan2(u.x * v.y - u.y * v.x, u.x * v.x + u.y * v.y);
    // atan2 of a cross and a dot product is good to ~eps absolute, whatever the angle.
    sum.solid += angle;
    sum.noise += std::fabs(angle) + 1.0;
    // Unit-disk sector between the azimuths of u and v: area angle/2, moment
    // (sin b - sin a, cos a - cos b) / 3.
    const double iu = 1.0 / u.r, iv = 1.0 / v.r;
    sum.area += 0.5 * angle;
    sum.mx += (v.y * iv - u.y * iu) * (1.0 / 3.0);
    sum.my += (u.x * iu - v.x * iv) * (1.0 / 3.0);
  }

  // |(T P, 1)|: on the unit circle it is 1 / cos a.
  double lift_norm(const FanPoint& p) const { return p.r == 1.0 ? inv_cos : std::sqrt(1.0 + t2 * p.r * p.r); }

  void triangle(const FanPoint& p, const FanPoint& q) {
    const double cr = p.x * q.y - p.y * q.x;
    const double dt = p.x * q.x + p.y * q.y;
    const double nb = lift_norm(p), nc = lift_norm(q);
    const double e = 2.0 * std::atan(t2 * cr / (nb * nc + nb + nc + 1.0 + t2 * dt)) * inv_versin;
    sum.solid += e;
    sum.noise += std::fabs(e) + 1.0;  // the cross product's own rounding, |P||Q| <= 1
    sum.area += 0.5 * cr;
    sum.mx += cr * (p.x + q.x) * (1.0 / 6.0);
    sum.my += cr * (p.y + q.y) * (1.0 / 6.0);
  }
};

}  // namespace

FanSum polygon_disk_fan(const ConeFrame& cone, const ProjectedPolygon& poly) {
  FanAccumulator acc{cone.tan_a * cone.tan_a, 1.0 / cone.versin_a, cone.inv_cos_a, {}};
  split_edges_by_unit_circle(poly, acc);
  return acc.sum;
}

bool polygon_hits_axis(const ConeFrame& cone, const Vec3* vertices, int n) {
  if (n < 3) return false;
  // Newell's normal (robust for non-convex polygons) gives the plane; the axis (0, 0, t)
  // meets it at t = N.V0 / N.z; inside by the even-odd rule in the parallel projection
  // along the axis.
  Vec3 normal, v0 = cone.frame.to_local(vertices[0] - cone.apex);
  bool inside = false;
  Vec3 prev = cone.frame.to_local(vertices[n - 1] - cone.apex);
  for (int i = 0; i < n; ++i) {
    const Vec3 cur = i == 0 ? v0 : cone.frame.to_local(vertices[i] - cone.apex);
    normal.x += (prev.y - cur.y) * (prev.z + cur.z);
    normal.y += (prev.z - cur.z) * (prev.x + cur.x);
    normal.z += (prev.x - cur.x) * (prev.y + cur.y);
    if ((prev.y > 0) != (cur.y > 0)) {
      const Vec3& lo = prev.y < cur.y ? prev : cur;
      const Vec3& hi = prev.y < cur.y ? cur : prev;
      if ((hi.x - lo.x) * (-lo.y) - (hi.y - lo.y) * (-lo.x) > 0) inside = !inside;
    }
    prev = cur;
  }
  if (!inside || normal.z == 0) return false;
  const double t = dot(normal, v0) / normal.z;
  return t > 0 && t >= cone.z_near;
}

}  // namespace coverage_detail

bool inout_polygon(const ConeFrame& cone, const Vec3& bound_center, double bound_radius,
                   const Vec3& plane_point, const Vec3& plane_normal) {
  if (!inout_sphere(cone, bound_center, bound_radius)) return false;
  // Entirely nearer than z_near: clipped away by the kernel.
  if (cone.z_near > 0) {
    const double zc = dot(bound_center - cone.apex, cone.frame.w);
    if (zc + bound_radius * (1.0 + 1e-12) < cone.z_near) return false;
  }
  // The plane test, unless the apex lies within rounding of the plane (the vertices may then
  // put it on either side).
  const double s = dot(plane_normal, plane_point - cone.apex);
  const double scale = length(bound_center - cone.apex) + bound_radius;
  if (std::fabs(s) <= 1e-12 * scale) return true;
  const double mw = s > 0 ? dot(plane_normal, cone.frame.w) : -dot(plane_normal, cone.frame.w);
  return mw > -(cone.sin_a * (1.0 + 1e-9) + 1e-12);
}

Coverage coverage_polygon(const ConeFrame& cone, const Vec3* vertices, int n,
                          CoverageMethod method, bool want_mask) {
  Coverage out;
  { static long tot[4]; static int reg2 = 0; if (!reg2) { reg2 = 1; std::atexit([] { std::fprintf(stderr, "total %ld n<3 %ld ray %ld\n", tot[0], tot[1], tot[2]); }); }
    tot[0]++; if (n < 3) tot[1]++; else if (!(cone.tan_a > 0)) tot[2]++; }
  if (n < 3) return out;
  if (!(cone.tan_a > 0)) {
    out.fraction = polygon_hits_axis(cone, vertices, n) ? 1.0 : 0.0;
    out.mask = want_mask && out.fraction > 0 ? kFullMask : 0;
    return out;
  }
  ProjectedPolygon poly;
  {
    static long cnt[8][3]; static int reg = 0;
    if (!reg) { reg = 1; std::atexit([] { for (int i = 0; i < 8; ++i) if (cnt[i][0]) std::fprintf(stderr, "code %d: %ld empty %ld fanzero %ld\n", i, cnt[i][0], cnt[i][1], cnt[i][2]); }); }
    // classify
    int any = 0, all = 31, oct_all = 15;
    const double k = cone.tan_a * (1.0 + 1e-6), k2 = k * std::sqrt(2.0);
    for (int i = 0; i < n; ++i) {
      const Vec3 p = cone.frame.to_local(vertices[i] - cone.apex);
      int c = (k * p.z - p.x < 0) | (k * p.z + p.x < 0) << 1 | (k * p.z - p.y < 0) << 2 | (k * p.z + p.y < 0) << 3 | (p.z - cone.z_near < 0) << 4;
      int o = (k2 * p.z - p.x - p.y < 0) | (k2 * p.z - p.x + p.y < 0) << 1 | (k2 * p.z + p.x - p.y < 0) << 2 | (k2 * p.z + p.x + p.y < 0) << 3;
      any |= c; all &= c; oct_all &= o;
    }
    int code = all ? 0 : oct_all ? 1 : any == 0 ? 2 : 3 + (__builtin_popcount(any) > 1) + (__builtin_popcount(any) > 2);
    project_polygon(cone, vertices, n, poly);
    cnt[code][0]++;
    if (poly.size() < 3) cnt[code][1]++;
    else if (method == CoverageMethod::exact) { const FanSum f = polygon_disk_fan(cone, poly); if (std::fabs(f.solid) <= 32 * 2.2e-16 * f.noise) cnt[code][2]++; }
  }
  if (poly.size() < 3) return out;
  if (method == CoverageMethod::approx) {
    out = polygon_approx(cone, poly);
  } else {
    const FanSum fan = polygon_disk_fan(cone, poly);
    // A sum within rounding of zero is zero: degenerate (collinear, edge-on) polygons and
    // polygons wholly outside the disk, whose sector sweeps cancel.
    if (std::fabs(fan.solid) <= 32 * 2.2e-16 * fan.noise) return out;
    out.fraction = std::min(1.0, std::fabs(fan.solid) / kTwoPi);
    if (out.fraction < 1 && fan.area != 0) out.cx = fan.mx / fan.area, out.cy = fan.my / fan.area;
  }
  if (want_mask)
    out.mask = mask_for(cone, out.fraction, PolygonSampleTest(poly));
  return out;
}

}  // namespace ct
