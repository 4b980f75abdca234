// Polygons seen from the apex: clip to a pyramid around the cone (and to z >= z_near),
// project centrally to normalized tangent coordinates, and classify points.
//
// Why clip against planes through the apex: they cut the spherical polygon along great
// circles that stay outside the cone, so the coverage is unchanged while every projected
// coordinate stays bounded; without it a vertex near the apex plane projects to ~1e300 and
// the line-circle intersections downstream lose every digit. The pyramid is wide, 64 cone
// radii (|X|, |Y| <= 64 (1 + 1e-6) Z tan a): polygons reaching beyond it, or behind the apex
// or z_near, are clipped in 3D; the rest (nearly all: a mesh triangle a few cone radii wide)
// projects as it is, 3 vertices rather than the up to 7 that clipping to the circumscribed
// square |X|, |Y| <= (1 + 1e-6) Z tan a made, and the fan and the masks run over 3 edges.
// That costs no accuracy: the fan's line-circle intersection is written for long edges (see
// split_edges_by_unit_circle), its crossings good to ~eps times the coordinates, which is
// what a cut point on the square would have been good to. Each cut point is interpolated
// from the inside vertex towards the outside one, so an edge shared by two polygons is cut
// identically in both whatever their windings (crack-free masks); an uncut edge is the same
// two projected vertices in both.
//
// Before any of it, one pass over the vertices rejects polygons wholly outside one of the
// circumscribed square pyramid's planes, z_near, or one of four diagonal planes tangent to
// the cone (x +- y <= sqrt 2 (1 + 1e-6) z tan a): together the circumscribed octagon, which
// also leaves out the square's corners. Half the candidates of a mesh render end there.
#include <cmath>

#include "core/coverage/coverage_detail.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace ct::coverage_detail {
namespace {

struct P3 {
  double x, y, z;
};

// Vertex storage that stays on the stack for small polygons (no zero-initialization).
template <int N>
class VertexBuffer {
 public:
  P3* reserve(int n) {
    if (n <= N) return inline_;
    heap_.resize(n);
    return heap_.data();
  }

 private:
  P3 inline_[N];
  std::vector<P3> heap_;
};

P3 cut(const P3& a, double fa, const P3& b, double fb) {
  const bool a_in = fa >= 0;
  const P3& in = a_in ? a : b;
  const P3& out = a_in ? b : a;
  const double f_in = a_in ? fa : fb, f_out = a_in ? fb : fa;
  const double s = f_in / (f_in - f_out);
  return {in.x + (out.x - in.x) * s, in.y + (out.y - in.y) * s, in.z + (out.z - in.z) * s};
}

// Sutherland-Hodgman against the half-space plane(P) >= 0; out must hold 2 n vertices. A
// non-convex polygon may come out with edges running back and forth along the plane: they
// lie outside the cone and cancel in the signed sums and the even-odd test.
template <class Plane>
int clip(const P3* in, int n, Plane plane, P3* out) {
  int m = 0;
  P3 prev = in[n - 1];
  double f_prev = plane(prev);
  for (int i = 0; i < n; ++i) {
    const P3 cur = in[i];
    const double f_cur = plane(cur);
    if ((f_cur >= 0) != (f_prev >= 0)) out[m++] = cut(prev, f_prev, cur, f_cur);
    if (f_cur >= 0) out[m++] = cur;
    prev = cur, f_prev = f_cur;
  }
  return m;
}

// Clips `cur` (m vertices) in place through the spare buffer, skipping the work when every
// vertex is inside. Returns the new count (0 when every vertex is outside).
template <int N, class Plane>
int clip_step(P3*& cur, int m, VertexBuffer<N>& a, VertexBuffer<N>& b, bool& in_a, Plane plane) {
  int outside = 0;
  for (int i = 0; i < m; ++i) outside += plane(cur[i]) < 0;
  if (outside == 0) return m;
  if (outside == m) return 0;
  P3* next = in_a ? b.reserve(2 * m) : a.reserve(2 * m);
  m = clip(cur, m, plane, next);
  cur = next;
  in_a = !in_a;
  return m;
}

constexpr double kWideRadii = 64.0, kClampRadii = 2 * kWideRadii;

double clamp_coordinate(double v) {
  if (!(v == v)) return 0.0;
  return v > kClampRadii ? kClampRadii : v < -kClampRadii ? -kClampRadii : v;
}
TangentPoint clamped(TangentPoint q) { return {clamp_coordinate(q.x), clamp_coordinate(q.y)}; }

}  // namespace

TangentPoint* ProjectedPolygon::resize(int n) {
  if (n <= kInline) {
    pts_ = inline_.pts;
  } else {
    heap_.resize(n);
    pts_ = heap_.data();
  }
  n_ = n;
  return pts_;
}

namespace {

// The slopes of the planes through the apex: the circumscribed square pyramid's
// (|x|, |y| <= k z), the four diagonal planes' (x +- y <= kd z) and the wide pyramid's (kw).
struct PyramidSlopes {
  double k, kd, kw;
  explicit PyramidSlopes(double tan_a) : k(tan_a * (1.0 + 1e-6)), kd(k * 1.4142135623730951), kw(k * kWideRadii) {}
};

// Where a polygon's vertices lie: per plane of the octagon, the largest value over the
// vertices, and the least of those (< 0: all outside one plane); their depths; the largest
// excess over the wide pyramid (> 0: some vertex outside it).
struct VertexExtent {
  double f_min, z_min, z_max, wide;
};

// The vertices in the cone's frame, relative to the apex (into `out`), and their extent.
VertexExtent to_frame(const ConeFrame& cone, const PyramidSlopes& sl, const Vec3* vertices, int n, P3* out) {
  const double k = sl.k, kd = sl.kd, kw = sl.kw;
  auto max = [](double a, double b) { return a > b ? a : b; };
  auto min = [](double a, double b) { return a < b ? a : b; };
  VertexExtent e{0, INFINITY, -INFINITY, 0};
#if defined(__SSE2__)
  // Two lanes (x, y) throughout, with the scalar arithmetic's operations in its order.
  const Frame& fr = cone.frame;
  const __m128d ux = _mm_set_pd(fr.v.x, fr.u.x), uy = _mm_set_pd(fr.v.y, fr.u.y), uz = _mm_set_pd(fr.v.z, fr.u.z);
  const __m128d apex = _mm_set_pd(cone.apex.y, cone.apex.x), sign = _mm_set_pd(-0.0, 0.0);
  const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffff));
  __m128d fm = _mm_set1_pd(-INFINITY), fp = fm, gm = fm, gp = fm, wv = fm;
  for (int i = 0; i < n; ++i) {
    const __m128d pxy = _mm_sub_pd(_mm_set_pd(vertices[i].y, vertices[i].x), apex);
    const double pz = vertices[i].z - cone.apex.z;
    const __m128d px = _mm_unpacklo_pd(pxy, pxy), py = _mm_unpackhi_pd(pxy, pxy), pzz = _mm_set1_pd(pz);
    // (dot(p, u), dot(p, v)) and dot(p, w), as Frame::to_local forms them.
    const __m128d xy = _mm_add_pd(_mm_add_pd(_mm_mul_pd(px, ux), _mm_mul_pd(py, uy)), _mm_mul_pd(pzz, uz));
    const double z = pxy[0] * fr.w.x + pxy[1] * fr.w.y + pz * fr.w.z;
    out[i] = {xy[0], xy[1], z};
    const __m128d kz = _mm_set1_pd(k * z), kdz = _mm_set1_pd(kd * z);
    fm = _mm_max_pd(fm, _mm_sub_pd(kz, xy)), fp = _mm_max_pd(fp, _mm_add_pd(kz, xy));
    // (x + y, x - y)
    const __m128d x2 = _mm_unpacklo_pd(xy, xy), y2 = _mm_xor_pd(_mm_unpackhi_pd(xy, xy), sign);
    const __m128d sd = _mm_add_pd(x2, y2);
    gm = _mm_max_pd(gm, _mm_sub_pd(kdz, sd)), gp = _mm_max_pd(gp, _mm_add_pd(kdz, sd));
    wv = _mm_max_pd(wv, _mm_sub_pd(_mm_and_pd(xy, abs_mask), _mm_set1_pd(kw * z)));
    e.z_min = z < e.z_min ? z : e.z_min, e.z_max = max(e.z_max, z);
  }
  const __m128d lo = _mm_min_pd(_mm_min_pd(fm, fp), _mm_min_pd(gm, gp));
  e.f_min = min(lo[0], lo[1]);
  e.wide = max(wv[0], wv[1]);
#else
  double f0 = -INFINITY, f1 = -INFINITY, f2 = -INFINITY, f3 = -INFINITY;
  double g0 = -INFINITY, g1 = -INFINITY, g2 = -INFINITY, g3 = -INFINITY;
  e.wide = -INFINITY;
  for (int i = 0; i < n; ++i) {
    const Vec3 p = cone.frame.to_local(vertices[i] - cone.apex);
    out[i] = {p.x, p.y, p.z};
    const double kz = k * p.z, kdz = kd * p.z, s = p.x + p.y, d = p.x - p.y;
    f0 = max(f0, kz - p.x), f1 = max(f1, kz + p.x), f2 = max(f2, kz - p.y), f3 = max(f3, kz + p.y);
    g0 = max(g0, kdz - s), g1 = max(g1, kdz + s), g2 = max(g2, kdz - d), g3 = max(g3, kdz + d);
    e.z_min = p.z < e.z_min ? p.z : e.z_min, e.z_max = max(e.z_max, p.z);
    e.wide = max(e.wide, max(std::fabs(p.x), std::fabs(p.y)) - kw * p.z);
  }
  e.f_min = min(min(min(f0, f1), min(f2, f3)), min(min(g0, g1), min(g2, g3)));
#endif
  return e;
}

// Clips the m vertices at `cur` to z >= z_near (when z_near > 0) and to the wide pyramid,
// moving `cur` into a or b when a plane cuts; returns how many are left.
template <int N>
int clip_to_wide_pyramid(P3*& cur, int m, VertexBuffer<N>& a, VertexBuffer<N>& b, double z_near, double kw) {
  bool in_a = true;
  if (z_near > 0) m = clip_step(cur, m, a, b, in_a, [z_near](const P3& p) { return p.z - z_near; });
  if (m > 0) m = clip_step(cur, m, a, b, in_a, [kw](const P3& p) { return kw * p.z - p.x; });
  if (m > 0) m = clip_step(cur, m, a, b, in_a, [kw](const P3& p) { return kw * p.z + p.x; });
  if (m > 0) m = clip_step(cur, m, a, b, in_a, [kw](const P3& p) { return kw * p.z - p.y; });
  if (m > 0) m = clip_step(cur, m, a, b, in_a, [kw](const P3& p) { return kw * p.z + p.y; });
  return m;
}

// Central projection to normalized tangent coordinates. Inside the wide pyramid Z >= 0; Z = 0
// only at the apex itself (an edge-on polygon), a vertex left out.
void project_vertices(const P3* cur, int m, double tan_a, ProjectedPolygon& out) {
  TangentPoint* pts = out.resize(m);
  const double inv_t = 1.0 / tan_a;
  int count = 0;
  for (int i = 0; i < m; ++i) {
    if (!(cur[i].z > 0)) continue;
    const double s = inv_t / cur[i].z;
    TangentPoint q{cur[i].x * s, cur[i].y * s};
    // Cut points within rounding of the apex (an edge through it) can land anywhere, even at
    // inf / inf; keep them finite (valid points are within 64 (1 + 1e-6)).
    if (!(std::fabs(q.x) <= kClampRadii && std::fabs(q.y) <= kClampRadii)) q = clamped(q);
    pts[count++] = q;
  }
  out.truncate(count >= 3 ? count : 0);
}

}  // namespace

void project_polygon(const ConeFrame& cone, const Vec3* vertices, int n, ProjectedPolygon& out) {
  out.resize(0);
  if (n < 3 || !(cone.tan_a > 0)) return;
  constexpr int kInline = 48;
  VertexBuffer<kInline> buf_a, buf_b;
  P3* cur = buf_a.reserve(n);
  const PyramidSlopes slopes(cone.tan_a);
  const VertexExtent e = to_frame(cone, slopes, vertices, n, cur);
  const double z_near = cone.z_near;
  const bool has_near = z_near > 0;
  // Wholly outside a plane that contains the cone's part beyond z_near: nothing is seen (one
  // branch, its outcome a coin toss for a mesh's candidates).
  if (e.f_min < 0 || (has_near && e.z_max < z_near)) return;
  int m = n;
  if ((has_near && e.z_min < z_near) || e.wide > 0) {
    m = clip_to_wide_pyramid(cur, m, buf_a, buf_b, z_near, slopes.kw);
    if (m < 3) return;
  }
  project_vertices(cur, m, cone.tan_a, out);
}

double projected_area2(const ProjectedPolygon& poly) {
  const int n = poly.size();
  double a = 0;
  for (int i = 0, j = n - 1; i < n; j = i++) a += poly[j].x * poly[i].y - poly[j].y * poly[i].x;
  return a;
}

PolygonSampleTest::PolygonSampleTest(const ProjectedPolygon& poly) {
  const int n = poly.size();
  if (n > kInline) {
    heap_.resize(n);
    edges_ = heap_.data();
  }
  for (int i = 0, j = n - 1; i < n; j = i++)
    if (upward_edge(poly[j], poly[i], &edges_[n_])) ++n_;
}

}  // namespace ct::coverage_detail
