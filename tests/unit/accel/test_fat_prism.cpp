// FatPrism, the solid a fat ray must pierce: it holds every point within rho of the
// polygon (conservative), it reaches at most ~2.3 rho beyond a flat polygon (tight), and its
// quads close up (every edge shared by two faces), so that a ray entering it crosses a face.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "accel/fat_prism.h"

namespace ct {
namespace {

Vec3 newell_normal(const std::vector<Vec3>& v) {
  Vec3 n;
  for (size_t i = 0; i < v.size(); ++i) {
    const Vec3& a = v[i];
    const Vec3& b = v[(i + 1) % v.size()];
    n += Vec3{(a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y)};
  }
  return normalize(n);
}

// Random polygons: triangles of any shape (slivers included), planar quads, slightly
// non-planar quads, and non-convex pentagons, at scales from 1e-4 to 1e3.
std::vector<Vec3> random_polygon(std::mt19937_64& rng, int kind) {
  std::uniform_real_distribution<double> u(-1, 1);
  const double scale = std::exp(std::log(1e-4) + std::log(1e7) * (u(rng) + 1) / 2);
  const Vec3 c{u(rng) * 10, u(rng) * 10, u(rng) * 10};
  auto point = [&] { return c + Vec3{u(rng), u(rng), u(rng)} * scale; };
  if (kind == 0) return {point(), point(), point()};
  if (kind == 1) {  // a sliver: the third vertex almost on the first edge
    const Vec3 a = point(), b = point();
    return {a, b, a + (b - a) * 0.5 + Vec3{u(rng), u(rng), u(rng)} * scale * 1e-4};
  }
  const Vec3 a = point(), e1 = point() - c, e2 = point() - c, n = cross(e1, e2);
  const double bump = kind == 3 ? 0.05 : 0;
  if (kind == 2 || kind == 3) return {a, a + e1, a + e1 + e2 + n * (bump / length(n) * scale), a + e2};
  return {a, a + e1 * 2, a + e1 + e2 * 0.3, a + e1 * 2 + e2, a + e2};  // non-convex
}

double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = std::clamp(dot(p - a, ab) / std::max(dot(ab, ab), 1e-300), 0.0, 1.0);
  return length(p - (a + ab * t));
}

double distance_to_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = normalize(cross(b - a, c - a));
  const Vec3 q = p - n * dot(p - a, n);
  const bool inside = dot(cross(b - a, q - a), n) >= 0 && dot(cross(c - b, q - b), n) >= 0 &&
                      dot(cross(a - c, q - c), n) >= 0;
  if (inside) return std::fabs(dot(p - a, n));
  return std::min({distance_to_segment(p, a, b), distance_to_segment(p, b, c), distance_to_segment(p, c, a)});
}

TEST(FatPrism, HoldsEveryPointWithinRhoOfThePolygon) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u01(0, 1);
  std::normal_distribution<double> g;
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const std::vector<Vec3> poly = random_polygon(rng, trial % 5);
    const Vec3 n = newell_normal(poly);
    if (!is_finite(n)) continue;
    double size = 0;
    for (const Vec3& v : poly) size = std::max(size, length(v - poly[0]));
    const double rho = size * std::exp(std::log(1e-9) + std::log(1e10) * u01(rng));
    FatPrism prism;
    ASSERT_TRUE(make_fat_prism(poly, n, rho, &prism));
    for (int k = 0; k < 200; ++k) {
      // A point of the polygon (or of its hull: the prism holds that too), moved by <= rho.
      std::vector<double> w(poly.size());
      double sum = 0;
      for (double& x : w) sum += x = -std::log(u01(rng));
      if (k % 4 == 0) std::fill(w.begin(), w.end(), 0), w[k % poly.size()] = sum = 1;  // a corner
      Vec3 p;
      for (size_t i = 0; i < poly.size(); ++i) p += poly[i] * (w[i] / sum);
      const Vec3 d = normalize(Vec3{g(rng), g(rng), g(rng)}) * (rho * std::sqrt(u01(rng)));
      const double rounding = 1e-12 * (size + 20);
      ASSERT_TRUE(prism.contains(p + d, rounding)) << "trial " << trial << " point " << k << " rho " << rho;
      ++checked;
    }
  }
  EXPECT_GT(checked, 300000);
}

TEST(FatPrism, ReachesLittleBeyondAFlatTriangle) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u01(0, 1);
  double worst = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const std::vector<Vec3> t = random_polygon(rng, trial % 2);
    const Vec3 n = newell_normal(t);
    if (!is_finite(n)) continue;
    const double rho = length(t[1] - t[0]) * std::exp(std::log(1e-6) + std::log(1e6) * u01(rng));
    FatPrism prism;
    ASSERT_TRUE(make_fat_prism(t, n, rho, &prism));
    for (const Vec3& corner : prism.points)
      worst = std::max(worst, distance_to_triangle(corner, t[0], t[1], t[2]) / rho);
  }
  // In the plane a corner is at most 2 rho out (a mitre up to 120 degrees, else two tangent
  // corners at most 1.42 rho out), and the caps are rho off the plane: sqrt(5) = 2.24.
  std::printf("farthest prism corner: %.4f rho from its triangle\n", worst);
  EXPECT_LE(worst, 2.2361);
}

TEST(FatPrism, QuadsCloseUp) {
  std::mt19937_64 rng(29);
  for (int trial = 0; trial < 500; ++trial) {
    const std::vector<Vec3> poly = random_polygon(rng, trial % 5);
    FatPrism prism;
    ASSERT_TRUE(make_fat_prism(poly, newell_normal(poly), 1e-3, &prism));
    const std::vector<uint32_t> q = prism.quads();
    ASSERT_EQ(q.size() % 4, 0u);
    std::map<std::pair<uint32_t, uint32_t>, int> edges;
    for (size_t f = 0; f < q.size(); f += 4) {
      std::vector<uint32_t> ring{q[f], q[f + 1], q[f + 2]};
      if (q[f + 3] != q[f + 2]) ring.push_back(q[f + 3]);
      for (size_t i = 0; i < ring.size(); ++i) {
        const uint32_t a = ring[i], b = ring[(i + 1) % ring.size()];
        ASSERT_LT(std::max(a, b), prism.points.size());
        ++edges[{std::min(a, b), std::max(a, b)}];
      }
    }
    for (const auto& [edge, count] : edges)
      ASSERT_EQ(count, 2) << "trial " << trial << " edge " << edge.first << "-" << edge.second;
  }
}

// Whether the segment from o to q crosses the quad (two triangles; a quad whose last two
// indices are equal is one), in double with a hair of tolerance.
bool segment_crosses_quad(const Vec3& o, const Vec3& q, const Vec3* c) {
  auto triangle = [&](const Vec3& a, const Vec3& b, const Vec3& d) {
    const Vec3 dir = q - o, e1 = b - a, e2 = d - a, pv = cross(dir, e2);
    const double det = dot(e1, pv);
    if (std::fabs(det) < 1e-300) return false;
    const Vec3 tv = o - a;
    const double u = dot(tv, pv) / det, qv_dot = dot(dir, cross(tv, e1)) / det, t = dot(e2, cross(tv, e1)) / det;
    const double tol = 1e-9;
    return u >= -tol && qv_dot >= -tol && u + qv_dot <= 1 + tol && t >= -tol && t <= 1 + tol;
  };
  return triangle(c[0], c[1], c[3]) || triangle(c[2], c[3], c[1]);
}

// A ray from an eye outside the prism to any point inside enters through a quad the eye
// sees: quads_facing drops only faces no such ray can cross first. Polygon prisms and the
// box fallback alike (it must list its faces in the same order).
TEST(FatPrism, FacingQuadsCatchEveryRayFromTheEye) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u01(0, 1);
  std::normal_distribution<double> g;
  int rays = 0;
  for (int trial = 0; trial < 600; ++trial) {
    FatPrism prism;
    if (trial % 3 == 0) {
      const Vec3 lo{g(rng), g(rng), g(rng)};
      prism = make_box_prism({lo, lo + Vec3{0.1 + u01(rng), 0.1 + u01(rng), 0.1 + u01(rng)}});
    } else {
      const std::vector<Vec3> poly = random_polygon(rng, trial % 5);
      ASSERT_TRUE(make_fat_prism(poly, newell_normal(poly), 0.05 * length(poly[1] - poly[0]) + 1e-6, &prism));
    }
    Vec3 centre;
    for (const Vec3& p : prism.points) centre += p / static_cast<double>(prism.points.size());
    double size = 0;
    for (const Vec3& p : prism.points) size = std::max(size, length(p - centre));
    Vec3 eye;
    do eye = centre + normalize(Vec3{g(rng), g(rng), g(rng)}) * size * (1.01 + 5 * u01(rng));
    while (prism.contains(eye, 0));
    const std::vector<uint32_t> q = prism.quads_facing(eye, 0);
    for (int k = 0; k < 50; ++k) {
      // A point inside: a random convex combination of the corners.
      Vec3 target;
      double sum = 0;
      std::vector<double> w(prism.points.size());
      for (double& x : w) sum += x = -std::log(u01(rng));
      for (size_t i = 0; i < w.size(); ++i) target += prism.points[i] * (w[i] / sum);
      bool crossed = false;
      for (size_t f = 0; f < q.size() && !crossed; f += 4) {
        const Vec3 c[4] = {prism.points[q[f]], prism.points[q[f + 1]], prism.points[q[f + 2]],
                           prism.points[q[f + 3]]};
        crossed = segment_crosses_quad(eye, target, c);
      }
      ASSERT_TRUE(crossed) << "trial " << trial << " ray " << k << (trial % 3 == 0 ? " (box)" : "");
      ++rays;
    }
  }
  EXPECT_EQ(rays, 600 * 50);
}

TEST(FatPrism, RefusesAPointPolygon) {
  const Vec3 p{1, 2, 3};
  FatPrism prism;
  EXPECT_FALSE(make_fat_prism(std::vector<Vec3>{p, p, p}, Vec3{0, 0, 1}, 0.1, &prism));
  EXPECT_FALSE(make_fat_prism(std::vector<Vec3>{p, p + Vec3{1, 0, 0}, p}, Vec3{0, 0, 1}, 0.0, &prism));
  // A segment is not refused: its prism is a box around it.
  ASSERT_TRUE(make_fat_prism(std::vector<Vec3>{p, p + Vec3{1, 0, 0}, p}, Vec3{0, 0, 1}, 0.1, &prism));
  EXPECT_TRUE(prism.contains(p + Vec3{1.09, 0.09, 0.09}, 0));
  EXPECT_FALSE(prism.contains(p + Vec3{0.5, 0, 0.2}, 0));
}

}  // namespace
}  // namespace ct
