// Building blocks of the coverage kernels (core/coverage/coverage_*.cpp), declared here so the unit
// tests can check each one on its own, regime by regime. Not part of the renderer's API:
// include core/coverage/coverage.h for that.
//
// Conventions: angles in radians; "versin" is 1 - cos, always carried as 2 sin^2(x/2) so that
// tiny angles keep their relative precision; t = tan^2(rho/2) parametrizes a cap of angular
// radius rho (versin = 2t / (1 + t), cap solid angle = 4 pi t / (1 + t)).
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "core/coverage/coverage.h"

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
// For a great circle at signed angular distance delta from the centre (|delta| <= rho):
// y = sqrt(sin(rho - delta) sin(rho + delta)), x = cos(rho) sin(delta).
double cap_segment_from_chord(double t, double y, double x);

// ---- The sphere as seen from the apex (coverage_sphere.cpp) -----------------------------

struct SphereView {
  bool apex_inside = false;
  double x = 0, y = 0, z = 0;  // centre in frame coordinates, relative to the apex
  double rho = 0, d = 0;       // distance of the centre from the axis / from the apex
  double radius = 0;
  double tangent = 0;  // L = sqrt(d^2 - R^2): apex to the silhouette
  // Sine and cosine of g = gamma - beta, the signed angle from the axis to the silhouette
  // (gamma: axis to centre, beta = asin(R / d): the silhouette's angular radius). No angle is
  // formed: every decision is a sign of a sine of a difference.
  double sin_gap = 0, cos_gap = 1;
};
SphereView view_sphere(const ConeFrame& cone, const Vec3& center, double radius);

// How the silhouette's cap and the cone's cap meet (a > 0), by signs of sines of
// differences of angles, so that exact and approx agree on what is empty or full.
enum class CapOverlap { disjoint, cone_inside, silhouette_inside, lens };
CapOverlap classify_sphere(const ConeFrame& cone, const SphereView& s);
// cap(beta) / cap(a), for CapOverlap::silhouette_inside.
double silhouette_over_cone(const ConeFrame& cone, const SphereView& s);

// Solid angle of cap(a) ∩ cap(beta) divided by cap(a), a > 0 (lens decomposed by the great
// circle through the two boundary intersections).
double sphere_fraction_exact(const ConeFrame& cone, const SphereView& s);

// Whether the direction through tangent point p meets the sphere (d > R assumed), for the
// mask: D = (T p, 1) meets it iff D.c >= 0 and (D.c)^2 - |D|^2 L^2 >= 0, which expands to
// u^2 + 2 z u + (R - rho)(R + rho) - (T L)^2 |p|^2 with u = T p.(x, y): every term is
// accurate on the scale of the cone (z^2 - L^2 = R^2 - rho^2 exactly), no square root.
// The sample tests (this, plane_contains_at, UpwardEdge) are written once over the number
// type T: double for one sample, DoubleLanes<N> (coverage_mask_lanes.h) for N at a time.
struct SphereSampleTest {
  double tx, ty, z, c, tl2;
  SphereSampleTest(const ConeFrame& cone, const SphereView& s)
      : tx(cone.tan_a * s.x), ty(cone.tan_a * s.y), z(s.z), c((s.radius - s.rho) * (s.radius + s.rho)),
        tl2(cone.tan_a * cone.tan_a * s.tangent * s.tangent) {}
  // r2 = x^2 + y^2.
  template <class T>
  auto inside(T x, T y, T r2) const {
    const T u = T(tx) * x + T(ty) * y;
    return (u + T(z) >= T(0.0)) & (u * (u + T(2.0 * z)) + T(c) - T(tl2) * r2 >= T(0.0));
  }
  bool operator()(TangentPoint p) const { return inside(p.x, p.y, p.x * p.x + p.y * p.y); }
};

// A shading point inside the covered part (planar lens model, clamped to the exact covered
// interval on the symmetry line); meaningful for 0 < fraction < 1.
TangentPoint sphere_centroid(const ConeFrame& cone, const SphereView& s);

// ---- The plane as seen from the apex (coverage_plane.cpp) -------------------------------

struct PlaneView {
  bool on_plane = false;          // apex exactly on the plane: nothing is seen
  double mx = 0, my = 0, mz = 0;  // unit normal pointing from the apex to the plane, frame coords
  double mxy = 0;                 // sqrt(mx^2 + my^2)
  // Sine and cosine of h, the signed angle from the horizon (boundary great circle) to the
  // axis (> 0: the axis reaches the plane): m.w and |m - (m.w) w| over |m|.
  double sin_h = 0, cos_h = 1;
};
PlaneView view_plane(const ConeFrame& cone, const Vec3& point, const Vec3& normal);
// Whether the horizon misses the cap (all or nothing) or cuts it, by the signs of
// sin(h -+ a) (h in [-pi/2, pi/2], a in [0, pi/2)); shared by exact and approx. A partial
// view has mxy > 0.
enum class HorizonCut { none_seen, all_seen, partial };
HorizonCut classify_plane(const ConeFrame& cone, const PlaneView& p);
// Planar centroid of the covered segment (exact: the horizon projects to a straight line).
TangentPoint plane_centroid(const ConeFrame& cone, const PlaneView& p);
// Whether the direction through tangent point (x, y) reaches the plane (T as for
// SphereSampleTest).
template <class T>
auto plane_contains_at(const PlaneView& p, double tan_a, T x, T y) {
  return T(tan_a) * (x * T(p.mx) + y * T(p.my)) + T(p.mz) > T(0.0);
}
inline bool plane_contains(const ConeFrame& cone, const PlaneView& p, TangentPoint q) {
  return plane_contains_at(p, cone.tan_a, q.x, q.y);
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

// A polygon clipped to a pyramid of 64 cone radii around the cone (and to z >= z_near) and
// centrally projected to normalized tangent coordinates (see coverage_polygon_clip.cpp);
// empty when it surely misses the cone. Small polygons stay on the stack.
class ProjectedPolygon {
 public:
  ProjectedPolygon() {}
  ProjectedPolygon(const ProjectedPolygon&) = delete;  // pts_ may point into inline_
  ProjectedPolygon& operator=(const ProjectedPolygon&) = delete;

  int size() const { return n_; }
  const TangentPoint& operator[](int i) const { return pts_[i]; }
  TangentPoint* resize(int n);  // contents are not kept
  void truncate(int n) { n_ = n < n_ ? n : n_; }

 private:
  static constexpr int kInline = 24;
  // Left uninitialized (a union with an empty constructor): zeroing it would cost as much
  // as projecting a triangle.
  union InlineStorage {
    InlineStorage() {}
    TangentPoint pts[kInline];
  } inline_;
  std::vector<TangentPoint> heap_;
  TangentPoint* pts_ = inline_.pts;
  int n_ = 0;
};
void project_polygon(const ConeFrame& cone, const Vec3* vertices, int n, ProjectedPolygon& out);

// A point handed to the fan accumulators: r = |(x, y)| and inv_r = 1 / r (0 at the origin),
// exactly 1 for the points where an edge crosses the unit circle (so accumulators can use
// sqrt(1 + T^2 r^2) = 1 / cos a there without a square root). Each vertex's are computed
// once, for the two edges that share it.
struct FanPoint {
  double x, y, r, inv_r;
};

// Splits each edge (p, q) of the projected polygon where it crosses the unit circle and
// hands the pieces to `acc`: acc.triangle(P, Q) for a piece inside the disk (the triangle
// O P Q lies in the disk), acc.sector(P, Q) for a piece outside (triangle O P Q ∩ disk is
// the sector between the azimuths of P and Q). Signed sums of the pieces over all edges give
// polygon ∩ disk for any simple polygon, either winding. Crossings come from the robust
// quadratic pair (-B -+ sqrt(disc)) / A = C / (-B +- sqrt(disc)), the discriminant formed
// without the cancellation of its textbook form for edges reaching far outside the disk.
template <class Accumulator>
void split_edges_by_unit_circle(const ProjectedPolygon& poly, Accumulator& acc) {
  const int n = poly.size();
  if (n == 0) return;
  auto vertex = [&](int k) {
    const TangentPoint& v = poly[k];
    const double r = std::sqrt(v.x * v.x + v.y * v.y);
    return FanPoint{v.x, v.y, r, r > 0 ? 1.0 / r : 0.0};
  };
  FanPoint p = vertex(n - 1);
  for (int i = 0; i < n; ++i) {
    const FanPoint q = vertex(i);
    const double dx = q.x - p.x, dy = q.y - p.y;
    const double A = dx * dx + dy * dy;
    if (A > 0) {
      // |p + s d|^2 = 1: A s^2 + 2 B s + C = 0.
      const double B = p.x * dx + p.y * dy;
      const double C = std::fma(p.x, p.x, std::fma(p.y, p.y, -1.0));
      // B^2 - A C = A - (p x d)^2: relative error ~eps |p| rather than B^2 - A C's eps |p|^2
      // (both terms ~ |p|^2 A), for the long edges that reach far outside the disk.
      const double cr = p.x * dy - p.y * dx;
      const double disc = A - cr * cr;
      double lo = 1, hi = 1;  // the inside part [lo, hi] of the edge, empty by default
      if (disc > 0) {
        const double sq = std::sqrt(disc);
        const double qq = B >= 0 ? -(B + sq) : sq - B;
        double r1 = qq / A, r2 = C / qq;
        if (r1 > r2) std::swap(r1, r2);
        lo = std::min(1.0, std::max(0.0, r1));
        hi = std::min(1.0, std::max(0.0, r2));
      }
      const FanPoint p1{p.x + lo * dx, p.y + lo * dy, 1.0, 1.0};
      const FanPoint p2{p.x + hi * dx, p.y + hi * dy, 1.0, 1.0};
      if (lo > 0) acc.sector(p, lo < 1 ? p1 : q);
      if (hi > lo) acc.triangle(lo > 0 ? p1 : p, hi < 1 ? p2 : q);
      if (hi < 1) acc.sector(hi > 0 ? p2 : p, q);
    }
    p = q;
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

// A projected polygon edge oriented upward for the even-odd crossing test (the point
// test below and the coverage masks): lower endpoint, upper y, and hi - lo. False for a
// horizontal edge, which never straddles a sample's y. The ray from a sample towards +x
// crosses the edge when the edge straddles the sample's y and the sample lies left of it
// (T as for SphereSampleTest).
struct UpwardEdge {
  double lo_x, lo_y, hi_y, dx, dy;
  template <class T>
  auto straddles(T y) const {
    return (T(lo_y) <= y) & (T(hi_y) > y);
  }
  template <class T>
  auto left_of(T x, T y) const {
    return T(dx) * (y - T(lo_y)) - T(dy) * (x - T(lo_x)) > T(0.0);
  }
};
inline bool upward_edge(const TangentPoint& a, const TangentPoint& b, UpwardEdge* e) {
  if (a.y == b.y) return false;
  const TangentPoint& lo = a.y < b.y ? a : b;
  const TangentPoint& hi = a.y < b.y ? b : a;
  *e = {lo.x, lo.y, hi.y, hi.x - lo.x, hi.y - lo.y};
  return true;
}

// Even-odd point test. Each edge is stored with its endpoints in a canonical order (lower y
// first), so that two polygons sharing an edge compute the same side test for every point,
// whatever their windings (crack-free masks). The loop over edges is branch-free.
class PolygonSampleTest {
 public:
  explicit PolygonSampleTest(const ProjectedPolygon& poly);
  PolygonSampleTest(const PolygonSampleTest&) = delete;
  PolygonSampleTest& operator=(const PolygonSampleTest&) = delete;
  bool operator()(TangentPoint p) const {
    bool inside = false;
    for (int k = 0; k < n_; ++k) inside ^= edges_[k].straddles(p.y) & edges_[k].left_of(p.x, p.y);
    return inside;
  }

 private:
  using Edge = UpwardEdge;
  static constexpr int kInline = 24;
  Edge inline_[kInline];
  std::vector<Edge> heap_;
  Edge* edges_ = inline_;
  int n_ = 0;
};
inline bool polygon_contains(const ProjectedPolygon& poly, TangentPoint p) { return PolygonSampleTest(poly)(p); }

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

// The 64 sample positions of a cone, structure of arrays (the mask builders test two or four
// samples per instruction), with their bounding box.
struct MaskSampleSet {
  alignas(16) double x[kMaskSamples];
  alignas(16) double y[kMaskSamples];
  alignas(16) double r2[kMaskSamples];  // x * x + y * y, as the sphere test forms it
  double x_min, x_max, y_min, y_max;
};
// The positions for this cone: the planar table for thin cones (a < 1e-4), otherwise from a
// small per-thread cache (least recently used out) keyed by the bits of (half_angle, tan_a,
// versin_a), the only inputs of the positions, so a hit returns exactly what a recomputation
// would. All primary cones of an image share one spread: one computation per thread. The
// reference is valid until this thread's next call.
constexpr int kMaskSampleCacheEntries = 4;
const MaskSampleSet& mask_sample_set(const ConeFrame& cone);

// The same, computed afresh one sample at a time (the reference for the two-lane
// computation behind the cache, for the tests).
void mask_sample_set_reference(const ConeFrame& cone, MaskSampleSet& out);

// The 64 sample positions for this cone (the same values as mask_sample_set).
void mask_samples(const ConeFrame& cone, TangentPoint out[kMaskSamples]);

// The masks of the three kernels, bit i set when sample i is inside, each equal bit for bit
// to build_mask with the per-sample test named (tests/unit/core/coverage/test_coverage_mask.cpp
// checks it), several samples per instruction (coverage_mask_kernels.h):
//  - sphere_mask: SphereSampleTest;
//  - plane_mask: plane_contains_at;
//  - polygon_mask: PolygonSampleTest (even-odd, edges in canonical order), edge by edge over
//    all samples. Edges that provably cannot change a bit are skipped or reduced to their
//    straddle test (see coverage_mask.cpp): the far edges of a polygon larger than the cone.
CoverageMask sphere_mask(const ConeFrame& cone, const SphereSampleTest& test);
CoverageMask plane_mask(const ConeFrame& cone, const PlaneView& p);
CoverageMask polygon_mask(const ConeFrame& cone, const ProjectedPolygon& poly);
// One polygon edge as the mask builders test it: straddle_only when the edge lies right of
// every sample it can straddle (see coverage_mask.cpp), so that its side test is known true.
struct MaskEdge : UpwardEdge {
  bool straddle_only;
};
// The builders test four samples per instruction (AVX2) where the CPU can, else two (SSE2),
// else one; the bits are the same. For the tests, which check every path: the widest lane
// count this build and CPU have (the default), and a switch to another (1, 2 or 4), which
// returns false and changes nothing when that one is not available.
int widest_mask_lanes();
bool use_mask_lanes(int lanes);

// Any per-sample test, one sample at a time (the reference for the builders above).
template <class Inside>
CoverageMask build_mask(const ConeFrame& cone, Inside&& inside) {
  const MaskSampleSet& s = mask_sample_set(cone);
  CoverageMask m = 0;
  // Branch-free: the bits of a partial overlap are unpredictable, a branch per sample would
  // cost more than the tests.
  for (int i = 0; i < kMaskSamples; ++i) m |= CoverageMask(inside(TangentPoint{s.x[i], s.y[i]})) << i;
  return m;
}

// Mask rule shared by every kernel: fraction 1 => full, fraction 0 => empty.
template <class Build>
CoverageMask mask_by_fraction(double fraction, Build&& build) {
  if (fraction >= 1.0) return kFullMask;
  if (fraction <= 0.0) return 0;
  return build();
}

}  // namespace ct::coverage_detail
