// Polygon checks and ear-clipping triangulation: see polygon_util.h.
#include "core/scene_io/polygon_util.h"

#include <cmath>

#include "core/scene_io/scene_ranges.h"

namespace ct {

Vec3 polygon_area_vector(const Vec3* v, size_t n) {
  Vec3 s;
  const Vec3 o = v[0];
  for (size_t i = 0; i < n; ++i) {
    const Vec3 a = v[i] - o;
    const Vec3 b = v[i + 1 == n ? 0 : i + 1] - o;
    s.x += (a.y - b.y) * (a.z + b.z);
    s.y += (a.z - b.z) * (a.x + b.x);
    s.z += (a.x - b.x) * (a.y + b.y);
  }
  return s;
}

static Box3 bounds(const Vec3* v, size_t n) {
  Box3 b;
  for (size_t i = 0; i < n; ++i) b.extend(v[i]);
  return b;
}

bool polygon_is_degenerate(const Vec3* v, size_t n) {
  if (n < 3) return true;
  // Beyond the range the area overflows and would look zero: such a polygon is kept for
  // the range check after loading to name (core/scene_io/scene_ranges.h).
  for (size_t i = 0; i < n; ++i)
    if (!within_coordinate_range(v[i])) return false;
  const Vec3 e = bounds(v, n).extent();
  const double extent = std::fmax(e.x, std::fmax(e.y, e.z));
  if (!(extent > 0)) return true;
  return length(polygon_area_vector(v, n)) <= 1e-12 * extent * extent;
}

PolygonFate polygon_fate(const Vec3* v, size_t n) {
  if (polygon_is_degenerate(v, n)) return PolygonFate::drop_degenerate;
  if (n == 3 || polygon_relative_nonplanarity(v, n) <= kPlanarTolerance) return PolygonFate::keep;
  return PolygonFate::split_nonplanar;
}

double polygon_relative_nonplanarity(const Vec3* v, size_t n) {
  const Box3 b = bounds(v, n);
  const double diag = length(b.extent());
  const Vec3 a = polygon_area_vector(v, n);
  const double len = length(a);
  if (!(diag > 0) || !(len > 0)) return 0;
  const Vec3 normal = a / len;
  Vec3 centroid;
  for (size_t i = 0; i < n; ++i) centroid += v[i];
  centroid = centroid / static_cast<double>(n);
  double worst = 0;
  for (size_t i = 0; i < n; ++i) worst = std::fmax(worst, std::fabs(dot(v[i] - centroid, normal)));
  return worst / diag;
}

namespace {
struct P2 {
  double x, y;
};
double cross2(const P2& o, const P2& a, const P2& b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }
bool inside_triangle(const P2& p, const P2& a, const P2& b, const P2& c) {
  return cross2(a, b, p) >= 0 && cross2(b, c, p) >= 0 && cross2(c, a, p) >= 0;
}
}  // namespace

std::vector<uint32_t> triangulate_mesh_face(const Vec3* v, size_t n, bool& used_fallback) {
  std::vector<uint32_t> tris;
  used_fallback = false;
  auto fan_from = [&](const std::vector<uint32_t>& ring) {
    for (size_t i = 1; i + 1 < ring.size(); ++i) {
      tris.push_back(ring[0]);
      tris.push_back(ring[i]);
      tris.push_back(ring[i + 1]);
    }
  };
  std::vector<uint32_t> ring(n);
  for (size_t i = 0; i < n; ++i) ring[i] = static_cast<uint32_t>(i);
  const Vec3 a = polygon_area_vector(v, n);
  if (n > 256 || !(length(a) > 0)) {
    used_fallback = n > 3;
    fan_from(ring);
    return tris;
  }
  // Project onto the plane of the area vector, seen from its tip: the outline is then
  // counterclockwise, and an ear is a convex corner with no other vertex inside.
  const Frame f = Frame::from_w(normalize(a));
  std::vector<P2> p(n);
  for (size_t i = 0; i < n; ++i) p[i] = {dot(v[i], f.u), dot(v[i], f.v)};
  while (ring.size() > 3) {
    bool clipped = false;
    const size_t m = ring.size();
    for (size_t i = 0; i < m; ++i) {
      const uint32_t ia = ring[(i + m - 1) % m], ib = ring[i], ic = ring[(i + 1) % m];
      if (cross2(p[ia], p[ib], p[ic]) <= 0) continue;  // reflex or flat corner
      bool empty = true;
      for (size_t k = 0; k < m && empty; ++k) {
        const uint32_t ik = ring[k];
        if (ik == ia || ik == ib || ik == ic) continue;
        if (inside_triangle(p[ik], p[ia], p[ib], p[ic])) empty = false;
      }
      if (!empty) continue;
      tris.insert(tris.end(), {ia, ib, ic});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
      break;
    }
    if (!clipped) {
      used_fallback = true;
      break;
    }
  }
  fan_from(ring);
  return tris;
}

}  // namespace ct
