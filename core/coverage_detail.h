// Building blocks of the coverage kernels (core/coverage_*.cpp), declared here so the unit
// tests can check each one on its own, regime by regime. Not part of the renderer's API:
// include core/coverage.h for that.
//
// Conventions: angles in radians; "versin" is 1 - cos, always carried as 2 sin^2(x/2) so that
// tiny angles keep their relative precision; t = tan^2(rho/2) parametrizes a cap of angular
// radius rho (versin = 2t / (1 + t), cap solid angle = 4 pi t / (1 + t)).
#pragma once

#include <cmath>
#include <utility>
#include <vector>

#include "core/coverage.h"

namespace ct::coverage_detail {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;

// ---- Spherical caps (coverage_cap.cpp) ------------------------------------------------

inline double tan2_half_from_versin(double versin) { return versin / (2.0 - versin); }
inline double cap_solid_angle(double t) { return 4.0 * kPi * t / (1.0 + t); }

// Solid angle of the segment of a cap (t = tan^2(rho/2), rho < pi/2) cut off by a great
// circle whose chord subtends psi in [0, 2 pi] at the cap's centre (psi > pi: the segment
// contains the centre).
double cap_segment_solid_angle(double t, double psi);
// The same with the chord's half-angle given as phi = atan2(y, x), y >= 0 (x < 0: psi > pi),
// which is how the kernels know it (no angle has to be formed for the quadrature regime).
double cap_segment_from_chord(double t, double y, double x);

// Half-angle phi (at the cap's centre) of the chord cut by a great circle at signed angular
// distance delta from the centre, |delta| <= rho; phi > pi/2 when delta < 0. The segment
// beyond the chord is cap_segment_solid_angle(t, 2 phi).
double cap_chord_half_angle(double rho, double cos_rho, double delta);

// ---- The sphere as seen from the apex (coverage_sphere.cpp) -----------------------------

struct SphereView {
  bool apex_inside = false;
  double x = 0, y = 0, z = 0;  // centre in frame coordinates, relative to the apex
  double rho = 0, d = 0;       // distance of the centre from the axis / from the apex
  double radius = 0;
  double tangent = 0;  // L = sqrt(d^2 - R^2): apex to the silhouette
  double sin_gap = 0, cos_gap = 1;  // of g = gamma - beta, the signed angle from the axis
                                    // to the silhouette
  // The angles themselves (three atan2), filled only when asked for: the approx method
  // works from the sines and cosines.
  double beta = 0;   // angular radius of the silhouette, asin(R / d)
  double gamma = 0;  // angle between the axis and the centre
  double gap = 0;    // g
};
SphereView view_sphere(const ConeFrame& cone, const Vec3& center, double radius, bool with_angles);

// Solid angle of cap(a) ∩ cap(beta) divided by cap(a), a > 0 (lens decomposed by the great
// circle through the two boundary intersections).
double sphere_fraction_exact(const ConeFrame& cone, const SphereView& s);

// Whether the direction through tangent point p meets the sphere (d > R assumed).
bool sphere_contains(const ConeFrame& cone, const SphereView& s, TangentPoint p);

// A shading point inside the covered part (planar lens model, clamped to the exact covered
// interval on the symmetry line), for 0 < fraction < 1.
TangentPoint sphere_centroid(const ConeFrame& cone, const SphereView& s);

// ---- The plane as seen from the apex (coverage_plane.cpp) -------------------------------

struct PlaneView {
  bool on_plane = false;     // apex exactly on the plane: nothing is seen
  double mx = 0, my = 0, mz = 0;  // unit normal pointing from the apex to the plane, frame coords
  double mxy = 0;            // sqrt(mx^2 + my^2)
  double h = 0;  // signed angle from the horizon (boundary great circle) to the axis, > 0 seen
};
PlaneView view_plane(const ConeFrame& cone, const Vec3& point, const Vec3& normal);
// Planar centroid of the covered segment (exact: the horizon projects to a straight line).
TangentPoint plane_centroid(const ConeFrame& cone, const PlaneView& p);
inline bool plane_contains(const ConeFrame& cone, const PlaneView& p, TangentPoint q) {
  return cone.tan_a * (q.x * p.mx + q.y * p.my) + p.mz > 0;
}

// ---- The unit disk, planar (coverage_disk.cpp) -----------------------------------------

// u - sin(u) for u in [0, pi] without cancellation (series below 1).
double u_minus_sin_u(double u);

// Area and first moment along e of {p : p.e >= delta} ∩ unit disk, delta clamped to [-1, 1].
struct DiskSegment {
  double area = 0, moment = 0;
};
DiskSegment unit_disk_segment(double delta);

// Centroid (coordinate along e) of the unit disk ∩ a disk spanning [lo, hi] along e
// (hi = +inf: the half-plane x >= lo), by planar moments. Requires lo < 1 and hi > -1.
double unit_disk_lens_centroid(double lo, double hi);

// ---- Polygons (coverage_polygon_clip.cpp, coverage_polygon.cpp) -------------------------

// A polygon clipped to the cone's circumscribed square pyramid (and to z >= z_near) and
// centrally projected to normalized tangent coordinates; small polygons stay on the stack.
class ProjectedPolygon {
 public:
  ProjectedPolygon() = default;
  ProjectedPolygon(const ProjectedPolygon&) = delete;  // points_ may point into inline_
  ProjectedPolygon& operator=(const ProjectedPolygon&) = delete;

  int size() const { return n_; }
  const TangentPoint* points() const { return pts_; }
  const TangentPoint& operator[](int i) const { return pts_[i]; }
  TangentPoint* resize(int n);  // contents are not kept
  void truncate(int n) { n_ = n < n_ ? n : n_; }

 private:
  static constexpr int kInline = 24;
  TangentPoint inline_[kInline];
  std::vector<TangentPoint> heap_;
  TangentPoint* pts_ = inline_;
  int n_ = 0;
};
void project_polygon(const ConeFrame& cone, const Vec3* vertices, int n, ProjectedPolygon& out);

// Splits each edge (p, q) of the projected polygon where it crosses the unit circle and
// hands the pieces to `acc`: acc.triangle(P, Q) for a piece inside the disk (the triangle
// O P Q lies in the disk), acc.sector(P, Q) for a piece outside (triangle O P Q ∩ disk is
// the sector between the azimuths of P and Q). Signed sums of the pieces over all edges give
// polygon ∩ disk for any simple polygon, either winding. Crossings come from the robust
// quadratic pair (-B -+ sqrt(disc)) / A = C / (-B +- sqrt(disc)).
template <class Accumulator>
void split_edges_by_unit_circle(const ProjectedPolygon& poly, Accumulator& acc) {
  const int n = poly.size();
  for (int i = 0, j = n - 1; i < n; j = i++) {
    const TangentPoint p = poly[j], q = poly[i];
    const double dx = q.x - p.x, dy = q.y - p.y;
    const double A = dx * dx + dy * dy;
    if (!(A > 0)) continue;
    // |p + s d|^2 = 1: A s^2 + 2 B s + C = 0.
    const double B = p.x * dx + p.y * dy;
    const double C = std::fma(p.x, p.x, std::fma(p.y, p.y, -1.0));
    const double disc = B * B - A * C;
    double lo = 1, hi = 1;  // the inside part [lo, hi] of the edge, empty by default
    if (disc > 0) {
      const double sq = std::sqrt(disc);
      const double qq = B >= 0 ? -(B + sq) : sq - B;
      double r1 = qq / A, r2 = C / qq;
      if (r1 > r2) std::swap(r1, r2);
      lo = std::fmin(1.0, std::fmax(0.0, r1));
      hi = std::fmin(1.0, std::fmax(0.0, r2));
    }
    const TangentPoint p1{p.x + lo * dx, p.y + lo * dy};
    const TangentPoint p2{p.x + hi * dx, p.y + hi * dy};
    if (lo > 0) acc.sector(p, lo < 1 ? p1 : q);
    if (hi > lo) acc.triangle(lo > 0 ? p1 : p, hi < 1 ? p2 : q);
    if (hi < 1) acc.sector(hi > 0 ? p2 : p, q);
  }
}

// Fan decomposition over the edges of the projected polygon: signed solid angle / versin_a of
// polygon ∩ cap (|value| / 2 pi is the fraction), plus the planar area and first moments of
// polygon ∩ unit disk (for the centroid). `noise` bounds the rounding of `solid`.
struct FanSum {
  double solid = 0, noise = 0;
  double area = 0, mx = 0, my = 0;  // planar, signed like `solid`
};
FanSum polygon_disk_fan(const ConeFrame& cone, const ProjectedPolygon& poly);

// Even-odd test; each edge is evaluated with its endpoints in a canonical order so that two
// polygons sharing an edge classify every point consistently (crack-free masks).
bool polygon_contains(const ProjectedPolygon& poly, TangentPoint p);

// a = 0: whether the axis meets the polygon at depth > max(0, z_near).
bool polygon_hits_axis(const ConeFrame& cone, const Vec3* vertices, int n);

// Signed planar area (x2) of the projected polygon; its sign gives the winding.
double projected_area2(const ProjectedPolygon& poly);

// ---- The approx method (coverage_approx.cpp) --------------------------------------------

// The paper's circle / half-plane estimate: fraction of a disk on the near side of a chord,
// u = (1 + x) / 2, x = signed distance / radius in [-1, 1]; a polynomial in sqrt(u) (see
// coverage_approx.cpp), odd around u = 1/2, exact at the ends: max error 2.5e-5.
double approx_halfplane_fraction(double u);

// Planar lens of the unit disk and a disk of radius r2 whose centre is at distance dist
// (gap = dist - r2, passed separately to keep its precision), over the unit disk's area.
double approx_lens_fraction(double dist, double r2, double gap);

Coverage sphere_approx(const ConeFrame& cone, const SphereView& s);
Coverage plane_approx(const ConeFrame& cone, const PlaneView& p);
Coverage polygon_approx(const ConeFrame& cone, const ProjectedPolygon& poly);
bool projected_is_convex(const ProjectedPolygon& poly);
// atan2 by an odd degree-11 polynomial on the octant (max error 1.9e-6 rad).
double approx_atan2(double y, double x);

// ---- Masks (coverage_mask.cpp) ----------------------------------------------------------

// The 64 sample positions for this cone (the planar table for thin cones).
void mask_samples(const ConeFrame& cone, TangentPoint out[kMaskSamples]);

template <class Inside>
CoverageMask build_mask(const ConeFrame& cone, Inside&& inside) {
  TangentPoint s[kMaskSamples];
  mask_samples(cone, s);
  CoverageMask m = 0;
  for (int i = 0; i < kMaskSamples; ++i)
    if (inside(s[i])) m |= CoverageMask(1) << i;
  return m;
}

// Mask rule shared by every kernel: fraction 1 => full, fraction 0 => empty.
template <class Inside>
CoverageMask mask_for(const ConeFrame& cone, double fraction, Inside&& inside) {
  if (fraction >= 1.0) return kFullMask;
  if (fraction <= 0.0) return 0;
  return build_mask(cone, inside);
}

}  // namespace ct::coverage_detail
