// Cylinder/cone tessellation: N facets, vertices at the documented radius, and the mean
// silhouette width over view directions equal to the true diameter.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "core/scene_io/tessellate.h"

namespace ct {
namespace {

Scene tessellate(const ConeSpec& c, int n) {
  Scene s;
  append_tessellated_cone(s, c, n, 0, {});
  s.finalize();
  return s;
}

double distance_to_axis(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 w = normalize(b - a);
  const Vec3 d = p - a;
  return length(d - w * dot(d, w));
}

TEST(Tessellate, QuadsAtTheDocumentedRadius) {
  const ConeSpec c{{1, 2, 3}, 0.5, {2, 3, 5}, 0.5};
  for (int n : {3, 4, 7, 16, 64}) {
    const Scene s = tessellate(c, n);
    ASSERT_EQ(s.polygons.size(), size_t(n));
    EXPECT_EQ(s.tessellated_cylinders(), 1);
    const double rho = 0.5 * std::numbers::pi / (n * std::sin(std::numbers::pi / n));
    EXPECT_DOUBLE_EQ(facet_radius(0.5, n), rho);
    for (const Polygon& p : s.polygons) {
      EXPECT_EQ(p.count, 4u);
      for (uint32_t i = 0; i < p.count; ++i)
        EXPECT_NEAR(distance_to_axis(s.vertices[p.first + i], c.base, c.apex), rho, 1e-12);
      // Outward: the normal points away from the axis.
      const Vec3 d = p.bound_center - c.base;
      const Vec3 w = normalize(c.apex - c.base);
      EXPECT_GT(dot(p.normal, d - w * dot(d, w)), 0);
    }
  }
}

TEST(Tessellate, ConesWithAPointGiveTriangles) {
  const Scene s = tessellate({{0, 0, 0}, 1, {0, 0, 1}, 0}, 12);
  ASSERT_EQ(s.polygons.size(), 12u);
  for (const Polygon& p : s.polygons) EXPECT_EQ(p.count, 3u);
  const Scene t = tessellate({{0, 0, 0}, 0, {0, 0, 1}, 2}, 5);
  for (const Polygon& p : t.polygons) EXPECT_EQ(p.count, 3u);
}

TEST(Tessellate, NegativeRadiiFaceInward) {
  const Scene s = tessellate({{0, 0, 0}, -1, {0, 0, 1}, -1}, 8);
  for (const Polygon& p : s.polygons) {
    EXPECT_LT(dot(p.normal, Vec3{p.bound_center.x, p.bound_center.y, 0}), 0);
    EXPECT_NEAR(std::hypot(s.vertices[p.first].x, s.vertices[p.first].y), facet_radius(1, 8), 1e-12);
  }
}

// Width of the facets' silhouette seen along `view`, measured across the axis.
double silhouette_width(const Scene& s, const Vec3& axis, const Vec3& view) {
  const Vec3 across = normalize(cross(axis, view));
  double lo = INFINITY, hi = -INFINITY;
  for (const Vec3& v : s.vertices) {
    lo = std::fmin(lo, dot(v, across));
    hi = std::fmax(hi, dot(v, across));
  }
  return hi - lo;
}

TEST(Tessellate, MeanSilhouetteWidthIsTheDiameter) {
  const double r = 0.75;
  const Vec3 base{0.3, -0.2, 0.1}, apex{1.3, 0.8, 2.1};
  const Vec3 axis = normalize(apex - base);
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g;
  for (int n : {3, 5, 8, 16}) {
    const Scene s = tessellate({base, r, apex, r}, n);
    double sum = 0;
    const int samples = 200000;
    for (int i = 0; i < samples; ++i) {
      const Vec3 view = normalize(Vec3{g(rng), g(rng), g(rng)});  // uniform on the sphere
      sum += silhouette_width(s, axis, view);
    }
    const double mean = sum / samples;
    EXPECT_NEAR(mean, 2 * r, 2 * r * 2e-3) << n << " segments";
    // The inscribed polygon (vertices at r) would be biased low by far more.
    const double inscribed = mean * r / facet_radius(r, n);
    EXPECT_GT(std::fabs(inscribed - 2 * r), 2 * r * 5e-3) << n;
  }
}

TEST(Tessellate, Problems) {
  EXPECT_EQ(cone_problem({{0, 0, 0}, 1, {0, 0, 1}, 1}), "");
  EXPECT_NE(cone_problem({{1, 1, 1}, 1, {1, 1, 1}, 1}).find("coincide"), std::string::npos);
  EXPECT_NE(cone_problem({{0, 0, 0}, 0, {0, 0, 1}, 0}).find("zero"), std::string::npos);
  EXPECT_NE(cone_problem({{0, 0, 0}, 1, {0, 0, 1}, -1}).find("opposite"), std::string::npos);
  EXPECT_NE(cone_problem({{0, 0, NAN}, 1, {0, 0, 1}, 1}).find("finite"), std::string::npos);
}

}  // namespace
}  // namespace ct
