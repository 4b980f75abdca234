#include "accel/fat_prism.h"

#include <algorithm>
#include <cmath>

namespace ct {

namespace {

struct P2 {
  double x, y;
};
double cross2(const P2& o, const P2& a, const P2& b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

// Counter-clockwise convex hull (Andrew's monotone chain), collinear points dropped.
std::vector<P2> convex_hull(std::vector<P2> p) {
  std::sort(p.begin(), p.end(), [](const P2& a, const P2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  p.erase(std::unique(p.begin(), p.end(), [](const P2& a, const P2& b) { return a.x == b.x && a.y == b.y; }),
          p.end());
  if (p.size() < 3) return p;
  std::vector<P2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross2(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

// Outward unit normal of the counter-clockwise edge a -> b: its right-hand side.
P2 outward(const P2& a, const P2& b) {
  const double ex = b.x - a.x, ey = b.y - a.y, len = std::hypot(ex, ey);
  return {ey / len, -ex / len};
}

// The corner of the two lines tangent to the circle of radius rho around v at unit
// normals a and b (angle between them < 180 degrees): v + rho (a + b) / (1 + a.b).
P2 tangent_corner(const P2& v, const P2& a, const P2& b, double rho) {
  const double s = rho / (1 + a.x * b.x + a.y * b.y);
  return {v.x + s * (a.x + b.x), v.y + s * (a.y + b.y)};
}

}  // namespace

bool make_fat_prism(std::span<const Vec3> vertices, const Vec3& normal, double rho, FatPrism* out) {
  if (vertices.empty() || !(rho > 0) || !is_finite(normal) || std::fabs(length(normal) - 1) > 1e-6) return false;
  const Frame f = Frame::from_w(normal);
  const Vec3 o = vertices[0];
  std::vector<P2> flat;
  double low = 0, high = 0;  // the polygon's extent along the normal, from o
  for (const Vec3& p : vertices) {
    const Vec3 d = p - o;
    flat.push_back({dot(d, f.u), dot(d, f.v)});
    low = std::min(low, dot(d, f.w));
    high = std::max(high, dot(d, f.w));
  }
  const std::vector<P2> hull = convex_hull(std::move(flat));
  if (hull.size() < 2) return false;

  // The cap: for each hull vertex, where its two edges pushed out by rho meet (a mitre),
  // or two tangent corners if the mitre would stick out more than 2 rho.
  std::vector<P2> cap;
  const size_t n = hull.size();
  for (size_t i = 0; i < n; ++i) {
    const P2& prev = hull[(i + n - 1) % n];
    const P2& v = hull[i];
    const P2& next = hull[(i + 1) % n];
    const P2 a = outward(prev, v), b = outward(v, next);
    const double c = a.x * b.x + a.y * b.y;
    if (c >= -0.5) {
      cap.push_back(tangent_corner(v, a, b, rho));
      continue;
    }
    const double turn = std::atan2(std::fabs(a.x * b.y - a.y * b.x), c);  // (120, 180] degrees
    const double ch = std::cos(turn / 2), sh = std::sin(turn / 2);
    const P2 mid{ch * a.x - sh * a.y, sh * a.x + ch * a.y};  // a turned halfway to b
    cap.push_back(tangent_corner(v, a, mid, rho));
    cap.push_back(tangent_corner(v, mid, b, rho));
  }

  FatPrism& prism = *out;
  const uint32_t m = static_cast<uint32_t>(cap.size());
  prism.ring = m;
  prism.points.clear();
  prism.faces.clear();
  low -= rho;
  high += rho;
  for (double h : {low, high})
    for (const P2& q : cap) prism.points.push_back(o + f.u * q.x + f.v * q.y + f.w * h);
  for (uint32_t i = 0; i < m; ++i) {
    const P2 side = outward(cap[i], cap[(i + 1) % m]);
    const Vec3 nrm = f.u * side.x + f.v * side.y;
    prism.faces.push_back({nrm, dot(nrm, prism.points[i])});
  }
  prism.faces.push_back({f.w, dot(f.w, o) + high});
  prism.faces.push_back({-f.w, -(dot(f.w, o) + low)});
  return true;
}

FatPrism make_box_prism(const Box3& b) {
  FatPrism p;
  p.ring = 4;
  for (double z : {b.lo.z, b.hi.z})
    for (const auto& [x, y] : {std::pair{b.lo.x, b.lo.y}, {b.hi.x, b.lo.y}, {b.hi.x, b.hi.y}, {b.lo.x, b.hi.y}})
      p.points.push_back({x, y, z});
  // The sides in ring order (the edges at y = lo, x = hi, y = hi, x = lo), top, bottom.
  p.faces = {{{0, -1, 0}, -b.lo.y}, {{1, 0, 0}, b.hi.x}, {{0, 1, 0}, b.hi.y},
             {{-1, 0, 0}, -b.lo.x}, {{0, 0, 1}, b.hi.z}, {{0, 0, -1}, -b.lo.z}};
  return p;
}

std::vector<uint32_t> FatPrism::quads() const {
  std::vector<uint32_t> q;
  const uint32_t m = ring;
  for (uint32_t i = 1; i + 1 < m; i += 2) {
    const uint32_t last = std::min(i + 2, m - 1);
    q.insert(q.end(), {0, i, i + 1, last, m, m + i, m + i + 1, m + last});
  }
  for (uint32_t i = 0; i < m; ++i) {
    const uint32_t j = (i + 1) % m;
    q.insert(q.end(), {i, j, m + j, m + i});
  }
  return q;
}

std::vector<uint32_t> FatPrism::quads_facing(const Vec3& eye, double slack) const {
  const std::vector<uint32_t> all = quads();
  const uint32_t m = ring, cap_quads = (m - 1) / 2;
  auto face_of = [&](size_t quad) -> const Face& {
    if (quad < 2 * cap_quads) return faces[quad % 2 ? m : m + 1];  // bottom and top caps, in turn
    return faces[quad - 2 * cap_quads];                            // sides, in ring order
  };
  std::vector<uint32_t> q;
  for (size_t i = 0; i < all.size() / 4; ++i) {
    const Face& f = face_of(i);
    if (dot(f.normal, eye) - f.offset >= -slack) q.insert(q.end(), all.begin() + 4 * i, all.begin() + 4 * i + 4);
  }
  return q;
}

bool FatPrism::contains(const Vec3& p, double slack) const {
  for (const Face& face : faces)
    if (dot(face.normal, p) - face.offset > slack) return false;
  return true;
}

}  // namespace ct
