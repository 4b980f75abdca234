// The approx method: the paper's planar polynomial approximations.
//
// Everything is reduced to the unit disk and half-planes, as in Amanatides 1984:
//  - circle / half-plane: fraction of a disk on the near side of a chord at signed distance
//    x (in radii) from its centre. The exact fraction behaves like (1 + x)^(3/2) at the ends,
//    which no polynomial in x follows: the best degree-7 odd one (f(+-1) exact, zero end
//    slopes) is off by 0.0030, and a big disk's thin segment, scaled by its radius^2 in
//    circle / circle, turns that into errors of ~0.02. So the polynomial is in
//    s = sqrt(u), u = (1 + x) / 2: f = s^3 (c0 + c1 s^2 + c2 s^4) on u <= 1/2 and 1 - f(1 - u)
//    above (odd around 1/2), minimax with f(1/2) = 1/2: max error 2.5e-5, relative error
//    <= 0.15% (so thin segments stay right when scaled). One square root per evaluation;
//  - circle / circle (spheres): the lens split by its radical line into a segment of each
//    disk, each by the polynomial. The paper's plane for it, the cross-section through CP
//    (cone circle T tan a against the outline R at distance SEP), measured 1e-3 / 0.13 /
//    0.33 / 0.93 worst errors for spreads < 1e-3 / < 0.1 / < 0.5 / <= 1.4 (spheres near the
//    apex: the outline in that plane is not R) and has no answer for centres behind the apex.
//    We use the equal-area (Lambert azimuthal) plane instead: the cone's cap maps to a disk of
//    exactly its area, the silhouette to a near-disk modelled by the disk over its exact
//    extent on the symmetry line. All from the view's sines and cosines: no trigonometry;
//  - plane: circle / half-plane with x = h / a, h the horizon's angular distance (the best
//    of the tan, sin and angle ratios we measured: 0.04 at a = 1.4 against 0.21 for tan);
//  - polygons: the paper measures the distance from the disk's centre to each edge and
//    applies the circle / half-plane estimate. For a convex polygon of which at most one
//    edge line crosses the disk (a cone at a big triangle's edge: the common case) that is
//    exact and costs one polynomial. With two or more crossing lines, 1 - sum of the
//    segments beyond them double-counts where those segments overlap (a vertex inside the
//    disk, or the centre outside the polygon): we measured errors up to 0.47. Those cases,
//    and non-convex polygons, use the planar fan of split_edges_by_unit_circle with
//    cross products for the triangles and a polynomial atan2 for the sectors.
// Areas are planar (in the equal-area plane, or for polygons the tangent plane), not solid
// angles: the error grows with the spread (the tests assert the measured bounds per band).
#include <algorithm>
#include <cmath>

#include "core/coverage/coverage_detail.h"

namespace ct::coverage_detail {
namespace {

// f(u) = u^(3/2) (c0 + c1 u + c2 u^2) on [0, 1/2] (minimax with f(1/2) = 1/2).
constexpr double kHalfplaneCoef[3] = {1.6950863449028375, -0.48565234287471776, -0.15218644436953443};

}  // namespace

double approx_halfplane_fraction(double u) {
  u = std::min(1.0, std::max(0.0, u));
  const bool upper = u > 0.5;
  const double v = upper ? 1.0 - u : u;
  const double* c = kHalfplaneCoef;
  const double p = v * std::sqrt(v) * (c[0] + v * (c[1] + v * c[2]));
  return upper ? 1.0 - p : p;
}

double approx_lens_fraction(double dist, double r2, double gap) {
  if (gap >= 1.0) return 0.0;            // disjoint
  if (gap <= -1.0) return 1.0;           // unit disk inside the other
  if (dist + r2 <= 1.0) return r2 * r2;  // the other inside the unit disk
  // Radical line at x_r from the unit disk's centre: (dist^2 + 1 - r2^2) / (2 dist) with
  // dist^2 - r2^2 = gap (dist + r2), exact when r2 >> 1.
  const double x_r = (gap * (dist + r2) + 1.0) / (2.0 * dist);
  // The other disk's part reaches x_r - gap = (1 - gap^2) / (2 dist) past its near edge.
  const double height2 = (1.0 - gap) * (1.0 + gap) / (2.0 * dist);
  const double f = approx_halfplane_fraction(0.5 * (1.0 - x_r)) +
                   r2 * r2 * approx_halfplane_fraction(0.5 * height2 / r2);
  return std::min(std::min(1.0, r2 * r2), std::max(0.0, f));
}

namespace {

// 2 sin(x/2) from sin x and cos x, without cancellation on either side of pi/2.
double chord_of(double sin_x, double cos_x) {
  if (cos_x > 0) return sin_x * std::sqrt(2.0 / (1.0 + cos_x));
  return std::copysign(std::sqrt(2.0 * (1.0 - cos_x)), sin_x);
}

}  // namespace

namespace {

// Equal-area (Lambert azimuthal) plane: polar angle theta -> radius 2 sin(theta / 2). The
// cap maps to a disk of exactly its area; the silhouette's image is modelled as the disk
// spanning its exact extent on the symmetry line, [2 sin(g/2), 2 sin((gamma + beta)/2)].
double equal_area_lens(const ConeFrame& cone, const SphereView& s) {
  const double R = s.radius, L = s.tangent, z = s.z, rho = s.rho, d2 = s.d * s.d;
  const double ra = std::sqrt(2.0 * cone.versin_a);
  const double lo = chord_of(s.sin_gap, s.cos_gap) / ra;
  // Past the antipode of the axis (gamma + beta > pi) the image is no longer a disk: its far
  // edge is the projection's rim.
  const double sin_far = (rho * L + z * R) / d2, cos_far = (z * L - rho * R) / d2;
  const double hi = sin_far < 0 ? 2.0 / ra : chord_of(sin_far, cos_far) / ra;
  return approx_lens_fraction(0.5 * (lo + hi), 0.5 * (hi - lo), lo);
}

}  // namespace

Coverage sphere_approx(const ConeFrame& cone, const SphereView& s) {
  Coverage out;
  // Empty, full and nested are decided (and the nested fraction computed) as by the exact
  // kernel: cheap, and it keeps the quick in/out test conservative for approx too.
  switch (classify_sphere(cone, s)) {
    case CapOverlap::disjoint: return out;
    case CapOverlap::cone_inside: out.fraction = 1.0; return out;
    case CapOverlap::silhouette_inside: out.fraction = silhouette_over_cone(cone, s); break;
    case CapOverlap::lens: out.fraction = equal_area_lens(cone, s); break;
  }
  if (out.fraction > 0 && out.fraction < 1 && s.rho > 0) {
    // Midpoint of the exact covered interval on the symmetry line (tangent coordinates):
    // inside the covered part, which is convex and symmetric about that line.
    const double T = cone.tan_a, cos_far = s.z * s.tangent - s.rho * s.radius;
    const double t_lo = s.sin_gap / (s.cos_gap * T);
    const double t_hi = cos_far > 0 ? (s.rho * s.tangent + s.z * s.radius) / (cos_far * T) : INFINITY;
    const double c = std::min(1.0, 0.5 * (std::max(t_lo, -1.0) + std::min(t_hi, 1.0)));
    out.cx = c * s.x / s.rho, out.cy = c * s.y / s.rho;
  }
  return out;
}

namespace {

// Half-plane {p.e >= -xt} in tangent coordinates (e unit, pointing into the covered side),
// whose horizon lies x = h / a spreads from the axis.
Coverage halfplane_approx(double x, double xt, double ex, double ey) {
  Coverage out;
  if (x >= 1.0) {
    out.fraction = 1.0;
    return out;
  }
  if (x <= -1.0) return out;
  out.fraction = approx_halfplane_fraction(0.5 * (1.0 + x));
  // Planar centroid of the covered segment in tangent coordinates: the moment exact, the
  // area by the polynomial; kept inside the segment, where the true centroid is.
  const double s2 = (1.0 - xt) * (1.0 + xt);
  const double area = kPi * approx_halfplane_fraction(0.5 * (1.0 + xt));
  double c = area > 0 ? (2.0 / 3.0) * s2 * std::sqrt(std::max(s2, 0.0)) / area : 0.0;
  if (!(c > -xt && c < 1.0)) c = 0.5 * (1.0 - xt);
  out.cx = c * ex, out.cy = c * ey;
  return out;
}

// atan(t) = t P(t^2) on [0, 1], P(1) = pi/4 (minimax, max error 1.9e-6).
constexpr double kAtanCoef[6] = {0.9999800182686132,   -0.3326474662021339,  0.19358035091228415,
                                 -0.11635513065928052, 0.052442209316406946, -0.011601818238441641};

inline double atan2_poly(double y, double x) {
  const double ax = std::fabs(x), ay = std::fabs(y);
  const double hi = std::max(ax, ay), lo = std::min(ax, ay);
  if (!(hi > 0)) return 0.0;
  const double t = lo / hi, t2 = t * t;
  const double* c = kAtanCoef;
  double r = t * (c[0] + t2 * (c[1] + t2 * (c[2] + t2 * (c[3] + t2 * (c[4] + t2 * c[5])))));
  if (ay > ax) r = 0.5 * kPi - r;
  if (x < 0) r = kPi - r;
  return std::copysign(r, y);
}

// Planar fan pieces: triangles by their cross product, sectors by differences of azimuths
// from the polynomial atan2. Each point's azimuth is computed the same way wherever it
// appears, so around a polygon that stays outside the disk the sweeps cancel exactly and
// the polynomial's error never shows up as a phantom coverage.
struct PlanarFan {
  double area = 0, mx = 0, my = 0, noise = 0;
  void sector(const FanPoint& u, const FanPoint& v) {
    double angle = atan2_poly(v.y, v.x) - atan2_poly(u.y, u.x);
    if (angle > kPi) angle -= kTwoPi;
    if (angle < -kPi) angle += kTwoPi;
    area += 0.5 * angle;
    noise += std::fabs(angle) + 1.0;  // each azimuth is good to ~eps absolute
    mx += (v.y * v.inv_r - u.y * u.inv_r) * (1.0 / 3.0);
    my += (u.x * u.inv_r - v.x * v.inv_r) * (1.0 / 3.0);
  }
  void triangle(const FanPoint& p, const FanPoint& q) {
    const double cr = p.x * q.y - p.y * q.x;
    area += 0.5 * cr;
    noise += std::fabs(cr) + 1.0;
    mx += cr * (p.x + q.x) * (1.0 / 6.0);
    my += cr * (p.y + q.y) * (1.0 / 6.0);
  }
};

}  // namespace

double approx_atan2(double y, double x) { return atan2_poly(y, x); }

Coverage plane_approx(const ConeFrame& cone, const PlaneView& v) {
  // Empty and full as decided by the exact kernel.
  Coverage out;
  switch (classify_plane(cone, v)) {
    case HorizonCut::all_seen: out.fraction = 1.0; return out;
    case HorizonCut::none_seen: return out;
    case HorizonCut::partial: break;
  }
  return halfplane_approx(std::atan2(v.sin_h, v.cos_h) / cone.half_angle, v.mz / (v.mxy * cone.tan_a), v.mx / v.mxy,
                          v.my / v.mxy);
}

bool projected_is_convex(const ProjectedPolygon& poly) {
  // Turns of one sign and edge directions whose x components change sign at most twice
  // (which rules out star polygons that turn consistently but wind twice).
  const int n = poly.size();
  if (n < 3) return false;
  int turn_sign = 0, flips = 0, prev_sx = 0, first_sx = 0;
  double ex = poly[0].x - poly[n - 1].x, ey = poly[0].y - poly[n - 1].y;
  for (int i = 0; i < n; ++i) {
    const TangentPoint& b = poly[i];
    const TangentPoint& c = poly[i + 1 < n ? i + 1 : 0];
    const double fx = c.x - b.x, fy = c.y - b.y;
    const double cr = ex * fy - ey * fx;
    const int s = (cr > 0) - (cr < 0);
    if (s != 0) {
      if (turn_sign != 0 && s != turn_sign) return false;
      turn_sign = s;
    }
    const int sx = (ex > 0) - (ex < 0);
    if (sx != 0) {
      if (prev_sx != 0 && sx != prev_sx) ++flips;
      if (first_sx == 0) first_sx = sx;
      prev_sx = sx;
    }
    ex = fx, ey = fy;
  }
  if (prev_sx != 0 && first_sx != 0 && prev_sx != first_sx) ++flips;
  return flips <= 2;
}

Coverage polygon_approx(const ConeFrame& cone, const ProjectedPolygon& poly) {
  Coverage out;
  const int n = poly.size();
  if (projected_is_convex(poly)) {
    // The paper's per-edge view: the disk's distance to each edge's line. When at most one
    // line crosses the disk, the convex polygon is, within the disk, that half-plane (or
    // everything, or nothing): one polynomial evaluation.
    const double area2 = projected_area2(poly);
    if (area2 == 0) return out;
    const double sigma = area2 > 0 ? 1.0 : -1.0;
    int crossing = 0;
    double x_cross = 0, nx = 0, ny = 0;
    for (int i = 0, j = n - 1; i < n && crossing < 2; j = i++) {
      const TangentPoint p = poly[j], q = poly[i];
      const double dx = q.x - p.x, dy = q.y - p.y;
      const double len = std::sqrt(dx * dx + dy * dy);
      if (!(len > 0)) continue;
      // Distance of the centre from the edge's line, > 0 inside (p x d rather than p x q,
      // which cancels for the short edges that clipping leaves).
      const double x_e = sigma * (p.x * dy - p.y * dx) / len;
      if (x_e <= -1.0) return out;  // the disk lies beyond this edge
      if (x_e < 1.0) ++crossing, x_cross = x_e, nx = -sigma * dy / len, ny = sigma * dx / len;
    }
    if (crossing == 0) {
      out.fraction = 1.0;
      return out;
    }
    if (crossing == 1)  // horizon at atan(x T) from the axis, as for planes
      return halfplane_approx(std::atan(x_cross * cone.tan_a) / cone.half_angle, x_cross, nx, ny);
  }
  // Two or more edges cross the disk: their segments beyond the edges may overlap, which
  // the paper's 1 - sum of segments double-counts (measured: errors up to 0.47 with a
  // vertex inside the disk or the centre outside the polygon). Use the planar fan instead.
  PlanarFan fan;
  split_edges_by_unit_circle(poly, fan);
  if (std::fabs(fan.area) <= 32 * 2.2e-16 * fan.noise) return out;
  out.fraction = std::min(1.0, std::fabs(fan.area) / kPi);
  if (out.fraction >= 1) return out;
  TangentPoint c{fan.mx / fan.area, fan.my / fan.area};
  // For slivers the polynomial's 1e-6 rad can move the centroid out of the covered part:
  // then take the exact planar moments.
  if (!(c.x * c.x + c.y * c.y < 1.0 && polygon_contains(poly, c))) {
    const FanSum exact = polygon_disk_fan(cone, poly);
    if (exact.area != 0) c = {exact.mx / exact.area, exact.my / exact.area};
  }
  out.cx = c.x, out.cy = c.y;
  return out;
}

}  // namespace ct::coverage_detail
