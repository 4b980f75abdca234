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
//
// Both kinds of angles are arguments of complex numbers (a sector's sweep is arg(u.v + i u x v),
// a triangle's E / 2 is arg(den + i T^2 P x Q)), so the pieces of each kind are multiplied
// together and the sum taken as one atan2 of the product, plus 2 pi per counted turn: two
// atan2 per polygon instead of one per piece (a triangle over the cone's rim has 4 to 5).
#include <algorithm>
#include <cmath>

#include "core/coverage/coverage_detail.h"

namespace ct {

using namespace coverage_detail;

namespace coverage_detail {
namespace {

// Sum of arguments: multiply the complex numbers, count the turns. Multiplying by w moves
// the argument by arg w; the product's principal argument jumps by -2 pi exactly when both
// factors lie in the upper half-plane and the product does not (and +2 pi for the lower),
// decided on the computed values and by signbit, as atan2 decides the sign of its result,
// so the count and the final atan2 agree even when the product sits on the negative real
// axis. Near +-pi the same-half products are free of cancellation (their imaginary part is
// a sum of two terms of one sign) and the mixed ones stay within (-pi, pi): the count is
// right where rounding could flip a sign. Each product rounds to ~eps relative (~eps rad),
// as one atan2 of a cross and a dot product does. Factors have modulus >= 1 (sector ends
// lie on or outside the unit circle; den >= 3); the product is rescaled by 2^-256, exactly,
// before it could overflow.
struct ArgumentSum {
  double re = 1, im = 0;
  int turns = 0;
  int count = 0;
  void add(double w_re, double w_im) {
    const double p_re = re * w_re - im * w_im, p_im = re * w_im + im * w_re;
    const bool up = !std::signbit(im), w_up = !std::signbit(w_im), p_up = !std::signbit(p_im);
    turns += int(up & w_up & !p_up) - int(!up & !w_up & p_up);
    re = p_re, im = p_im;
    if (!(std::fabs(re) + std::fabs(im) <= 0x1p256)) re *= 0x1p-256, im *= 0x1p-256;
    ++count;
  }
  double value() const {
    if (count == 0) return 0.0;
    // Small arguments by atan's series, to x^7 (the next term is below 1.2e-25 relative at
    // |x| <= 1e-3): the halves of a primary cone's triangles sum to a few 1e-6 rad, and
    // libm's atan2 was a quarter of a triangle's coverage evaluation.
    if (turns == 0 && re > 0 && std::fabs(im) <= 1e-3 * re) {
      const double x = im / re, x2 = x * x;
      return x * (1.0 - x2 * (1.0 / 3.0 - x2 * (1.0 / 5.0 - x2 * (1.0 / 7.0))));
    }
    return std::atan2(im, re) + kTwoPi * turns;
  }
};

struct FanAccumulator {
  double t2;  // tan^2 a
  double inv_versin, inv_cos;
  FanSum sum;
  ArgumentSum sweeps, halves;  // of the sectors; of the triangles (E / 2 each)

  void sector(const FanPoint& u, const FanPoint& v) {
    // The argument of (dot, cross) is good to ~eps absolute, whatever the angle.
    sweeps.add(u.x * v.x + u.y * v.y, u.x * v.y - u.y * v.x);
    // Unit-disk sector between the azimuths of u and v: area angle/2 (in finish), moment
    // (sin b - sin a, cos a - cos b) / 3.
    sum.mx += (v.y * v.inv_r - u.y * u.inv_r) * (1.0 / 3.0);
    sum.my += (u.x * u.inv_r - v.x * v.inv_r) * (1.0 / 3.0);
  }

  // |(T P, 1)|: on the unit circle it is 1 / cos a.
  double lift_norm(const FanPoint& p) const { return p.r == 1.0 ? inv_cos : std::sqrt(1.0 + t2 * p.r * p.r); }

  void triangle(const FanPoint& p, const FanPoint& q) {
    const double cr = p.x * q.y - p.y * q.x;
    const double dt = p.x * q.x + p.y * q.y;
    const double nb = lift_norm(p), nc = lift_norm(q);
    halves.add(nb * nc + nb + nc + 1.0 + t2 * dt, t2 * cr);
    sum.area += 0.5 * cr;
    sum.mx += cr * (p.x + q.x) * (1.0 / 6.0);
    sum.my += cr * (p.y + q.y) * (1.0 / 6.0);
  }

  FanSum finish() {
    const double angle = sweeps.value(), e = 2.0 * halves.value() * inv_versin;
    sum.solid = angle + e;
    sum.area += 0.5 * angle;
    // One per piece, as for a sum of one atan2 per piece: its factor's rounding (a few eps
    // rad, like one atan2 of a cross and a dot product) and the cross product's own.
    sum.noise = std::fabs(angle) + std::fabs(e) + (sweeps.count + halves.count);
    return sum;
  }
};

}  // namespace

FanSum polygon_disk_fan(const ConeFrame& cone, const ProjectedPolygon& poly) {
  FanAccumulator acc{cone.tan_a * cone.tan_a, 1.0 / cone.versin_a, cone.inv_cos_a, {}, {}, {}};
  split_edges_by_unit_circle(poly, acc);
  return acc.finish();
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

bool inout_polygon(const ConeFrame& cone, const Vec3& bound_center, double bound_radius, const Vec3& plane_point,
                   const Vec3& plane_normal) {
  if (!inout_sphere(cone, bound_center, bound_radius)) return false;
  // Entirely nearer than z_near: clipped away by the kernel.
  if (cone.z_near > 0) {
    const double zc = dot(bound_center - cone.apex, cone.frame.w);
    if (zc + bound_radius * (1.0 + 1e-12) < cone.z_near) return false;
  }
  // The plane test, unless the apex lies within rounding of the plane (the vertices may then
  // put it on either side). The scale by the 1-norm, which bounds the length from above
  // (a wider band, still conservative, and no square root).
  const double s = dot(plane_normal, plane_point - cone.apex);
  const Vec3 to_center = bound_center - cone.apex;
  const double scale = std::fabs(to_center.x) + std::fabs(to_center.y) + std::fabs(to_center.z) + bound_radius;
  if (std::fabs(s) <= 1e-12 * scale) return true;
  const double mw = s > 0 ? dot(plane_normal, cone.frame.w) : -dot(plane_normal, cone.frame.w);
  return mw > -(cone.sin_a * (1.0 + 1e-9) + 1e-12);
}

namespace {

// Below this many vertices projecting is as cheap as the test that would skip it, unless
// the polygon is far wider than the cone where it is (a floor under the scene, seen in
// most pixels): projecting that one means clipping it to the wide pyramid. Its first two
// edges both longer than kHoldsConeMinWidth cone radii at its first vertex say so (a long
// thin facet, which cannot hold the cone, fails on its short edge).
constexpr int kHoldsConeMinVertices = 8;
constexpr double kHoldsConeMinWidth = 16.0;

double sqr(double x) { return x * x; }

// Big polygons (a gear's 144-vertex face) often hold the whole cone, and the exact kernel
// then projects and clips every vertex to find coverage 1. This finds that case in one
// pass over the edges. The cone meets the polygon's plane in an ellipse when the plane is
// steeper than the cone's rim (|n.w| > tan a |n x w|); its points lie at axial depths
// between t_min and t_max and within t_max tan a of the axis, so within
// R = sqrt((t_max - t_min)^2 + (t_max tan a)^2) of the axis point c. If c is inside the
// polygon and every edge is farther than R from c, every direction of the cone hits it.
// Anything near a limit (grazing planes, the near depth, an edge within R, a polygon not
// flat to 1e-9) answers false, and the exact kernel decides.
bool polygon_holds_cone(const ConeFrame& cone, const Vec3* v, int n) {
  const Vec3 o = v[0];
  Vec3 nn;
  double size = 0;
  for (int i = 1; i + 1 < n; ++i) nn += cross(v[i] - o, v[i + 1] - o);
  for (int i = 1; i < n; ++i) size = std::max(size, length_squared(v[i] - o));
  const double len = length(nn);
  if (!(len > 0)) return false;
  const Vec3 normal = nn / len;
  size = std::sqrt(size);
  for (int i = 1; i < n; ++i)
    if (std::fabs(dot(normal, v[i] - o)) > 1e-9 * size) return false;
  // The plane's offset from the apex through the vertex nearest to it: the normal's
  // rounding (about 1e-16 of the polygon's size over its thinnest part) times the distance
  // to the vertex used is the offset's error, and through a vertex 1e8 away it may flip
  // the apex's side (a spike of a polygon, fuzz_coverage's regressions).
  Vec3 nearest = o;
  for (int i = 1; i < n; ++i)
    if (length_squared(v[i] - cone.apex) < length_squared(nearest - cone.apex)) nearest = v[i];
  const ConePlaneSpan span = cone_plane_span(cone, normal, nearest);
  if (!span.bounded) return false;
  const double t_c = span.axis, t_min = span.near, t_max = span.far;
  if (cone.z_near > 0 && !(t_min > cone.z_near * (1 + 1e-9))) return false;
  const double reach2 = (sqr(t_max - t_min) + sqr(t_max * cone.tan_a)) * (1 + 1e-6) + sqr(1e-9 * (size + t_max));
  const Vec3 c = cone.apex + cone.frame.w * t_c;
  // Crossing count in the plane's projection that drops the normal's largest axis.
  const int drop = std::fabs(normal.x) > std::fabs(normal.y) ? (std::fabs(normal.x) > std::fabs(normal.z) ? 0 : 2)
                                                             : (std::fabs(normal.y) > std::fabs(normal.z) ? 1 : 2);
  const int ax = drop == 0 ? 1 : 0, ay = drop == 2 ? 1 : 2;
  bool inside = false;
  for (int i = 0, j = n - 1; i < n; j = i++) {
    const Vec3& a = v[j];
    const Vec3& b = v[i];
    const Vec3 ab = b - a, ac = c - a;
    const double l2 = length_squared(ab);
    const double t = l2 > 0 ? std::clamp(dot(ac, ab) / l2, 0.0, 1.0) : 0.0;
    if (length_squared(ac - ab * t) <= reach2) return false;
    const double ay_ = a[ay], by_ = b[ay], cy = c[ay];
    if ((ay_ > cy) != (by_ > cy)) {
      const double x = a[ax] + (cy - ay_) / (by_ - ay_) * (b[ax] - a[ax]);
      if (x > c[ax]) inside = !inside;
    }
  }
  return inside;
}

// After projection the cone is the unit disk. When the origin lies on one side of every
// edge's line, farther than 1 (with slack against rounding), the disk lies in every edge's
// half-plane, so in the polygon's kernel: the polygon covers the whole cone (for a polygon
// wound more than once, the fan's sum would be larger and be clamped to 1 all the same).
// That is a quarter of the triangles' evaluations on tetra, and it spares the fan's sector
// sweeps and their atan2.
bool projected_holds_disk(const ProjectedPolygon& poly) {
  const int n = poly.size();
  int sign = 0;
  for (int i = 0, j = n - 1; i < n; j = i++) {
    const TangentPoint& a = poly[j];
    const TangentPoint& b = poly[i];
    const double cr = a.x * b.y - a.y * b.x;  // twice the signed area of (origin, a, b)
    const double ex = b.x - a.x, ey = b.y - a.y;
    // Distance of the origin from the line ab is |cr| / |b - a|.
    if (!(cr * cr > (1 + 1e-9) * (ex * ex + ey * ey))) return false;
    const int s = cr > 0 ? 1 : -1;
    if (sign != 0 && s != sign) return false;
    sign = s;
  }
  return sign != 0;
}

bool worth_testing_holds_cone(const ConeFrame& cone, const Vec3* v, int n) {
  if (n >= kHoldsConeMinVertices) return true;
  const double reach2 = sqr(kHoldsConeMinWidth * cone.tan_a) * length_squared(v[0] - cone.apex);
  return length_squared(v[1] - v[0]) > reach2 && length_squared(v[2] - v[1]) > reach2;
}

}  // namespace

Coverage coverage_polygon(const ConeFrame& cone, const Vec3* vertices, int n, CoverageMethod method, bool want_mask) {
  Coverage out;
  if (n < 3) return out;
  if (!(cone.tan_a > 0)) {
    out.fraction = polygon_hits_axis(cone, vertices, n) ? 1.0 : 0.0;
    out.mask = want_mask && out.fraction > 0 ? kFullMask : 0;
    return out;
  }
  if (method == CoverageMethod::exact && worth_testing_holds_cone(cone, vertices, n) &&
      polygon_holds_cone(cone, vertices, n)) {
    out.fraction = 1.0;
    out.mask = want_mask ? kFullMask : 0;
    return out;
  }
  ProjectedPolygon poly;
  project_polygon(cone, vertices, n, poly);
  if (poly.size() < 3) return out;
  if (method == CoverageMethod::exact && projected_holds_disk(poly)) {
    out.fraction = 1.0;
    out.mask = want_mask ? kFullMask : 0;
    return out;
  }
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
  if (want_mask) out.mask = mask_by_fraction(out.fraction, [&] { return polygon_mask(cone, poly); });
  return out;
}

}  // namespace ct
