// Polygons seen from the apex: clip to the cone's circumscribed square pyramid (and to
// z >= z_near), project centrally to normalized tangent coordinates, and classify points.
//
// Why clip in 3D against planes through the apex: they cut the spherical polygon along great
// circles that stay outside the cone (the pyramid |X|, |Y| <= (1 + 1e-6) Z tan a contains
// the cap), so the coverage is unchanged while every projected coordinate is bounded by
// ~1.4; without it a vertex near the apex plane projects to ~1e300 and the line-circle
// intersections downstream lose every digit. Each cut point is interpolated from the inside
// vertex towards the outside one, so an edge shared by two polygons is cut identically in
// both whatever their windings (crack-free masks).
#include <cmath>

#include "core/coverage_detail.h"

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

void project_polygon(const ConeFrame& cone, const Vec3* vertices, int n, ProjectedPolygon& out) {
  out.resize(0);
  if (n < 3 || !(cone.tan_a > 0)) return;
  constexpr int kInline = 48;
  VertexBuffer<kInline> buf_a, buf_b;
  P3* cur = buf_a.reserve(n);
  for (int i = 0; i < n; ++i) {
    const Vec3 p = cone.frame.to_local(vertices[i] - cone.apex);
    cur[i] = {p.x, p.y, p.z};
  }
  const double k = cone.tan_a * (1.0 + 1e-6), z_near = cone.z_near;
  int m = n;
  bool in_a = true;
  m = clip_step(cur, m, buf_a, buf_b, in_a, [k](const P3& p) { return k * p.z - p.x; });
  if (m > 0) m = clip_step(cur, m, buf_a, buf_b, in_a, [k](const P3& p) { return k * p.z + p.x; });
  if (m > 0) m = clip_step(cur, m, buf_a, buf_b, in_a, [k](const P3& p) { return k * p.z - p.y; });
  if (m > 0) m = clip_step(cur, m, buf_a, buf_b, in_a, [k](const P3& p) { return k * p.z + p.y; });
  if (m > 0 && z_near > 0) m = clip_step(cur, m, buf_a, buf_b, in_a, [z_near](const P3& p) { return p.z - z_near; });
  if (m < 3) return;
  TangentPoint* p = out.resize(m);
  int k_out = 0;
  const double inv_t = 1.0 / cone.tan_a;
  for (int i = 0; i < m; ++i) {
    // Inside the pyramid Z >= 0; Z = 0 only at the apex itself (an edge-on polygon).
    if (!(cur[i].z > 0)) continue;
    const double s = inv_t / cur[i].z;
    p[k_out++] = {cur[i].x * s, cur[i].y * s};
  }
  out.truncate(k_out >= 3 ? k_out : 0);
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
  for (int i = 0, j = n - 1; i < n; j = i++) {
    const TangentPoint& a = poly[j];
    const TangentPoint& b = poly[i];
    if (a.y == b.y) continue;  // never straddles
    const TangentPoint& lo = a.y < b.y ? a : b;
    const TangentPoint& hi = a.y < b.y ? b : a;
    edges_[n_++] = {lo.x, lo.y, hi.y, hi.x - lo.x, hi.y - lo.y};
  }
}

}  // namespace ct::coverage_detail
