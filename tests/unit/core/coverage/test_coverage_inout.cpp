// The quick in/out tests must be conservative: never "out" when a kernel (exact or approx)
// finds coverage > 0, over random configurations at every spread (tiny and huge cones), including
// configurations placed at the tests' own boundaries. They must also reject something.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/coverage/coverage.h"
#include "tests/unit/core/coverage/test_coverage_configs.h"

namespace ct {
namespace {

using testcfg::frame_direction;

struct Bound {
  Vec3 center;
  double radius;
  Vec3 normal;
};

// What a caller would precompute for a polygon: vertex centroid and farthest vertex, Newell
// normal.
Bound polygon_bound(const std::vector<Vec3>& v) {
  Bound b{{0, 0, 0}, 0, {0, 0, 0}};
  for (const Vec3& p : v) b.center += p;
  b.center = b.center / static_cast<double>(v.size());
  for (const Vec3& p : v) b.radius = std::fmax(b.radius, length(p - b.center));
  for (size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    b.normal.x += (v[j].y - v[i].y) * (v[j].z + v[i].z);
    b.normal.y += (v[j].z - v[i].z) * (v[j].x + v[i].x);
    b.normal.z += (v[j].x - v[i].x) * (v[j].y + v[i].y);
  }
  const double len = length(b.normal);
  if (len > 0) b.normal = b.normal / len;
  return b;
}

TEST(CoverageInout, SphereTestIsConservative) {
  testcfg::Rng rng(51);
  int rejected = 0, total = 0;
  for (int i = 0; i < 20000; ++i) {
    testcfg::SphereCase c = testcfg::random_sphere(rng, 1e-9, 1.5);
    if (i % 4 == 0) {
      // At the test's boundary: silhouette tangent to the cone, within a hair either way.
      const double a = c.cone.half_angle, beta = rng.uniform(1e-3, 1.4) * rng.uniform(0, 1);
      const double gamma = std::fmin(M_PI, a + beta) * (1 + rng.uniform(-1e-12, 1e-12));
      const double d = rng.log_uniform(1e-4, 1e7);
      c.center = c.cone.apex + frame_direction(c.cone, gamma, rng.uniform(0, 2 * M_PI)) * d;
      c.radius = d * std::sin(beta);
      if (!(c.radius > 0)) continue;
    }
    ++total;
    if (inout_sphere(c.cone, c.center, c.radius)) continue;
    ++rejected;
    for (CoverageMethod m : {CoverageMethod::exact, CoverageMethod::approx})
      EXPECT_EQ(coverage_sphere(c.cone, c.center, c.radius, m).fraction, 0.0)
          << "config " << i << " (" << c.kind << ") a=" << c.cone.half_angle;
  }
  std::printf("inout_sphere rejected %d of %d\n", rejected, total);
  EXPECT_GT(rejected, total / 10);
}

TEST(CoverageInout, PlaneTestIsConservative) {
  testcfg::Rng rng(52);
  int rejected = 0, total = 0;
  for (int i = 0; i < 20000; ++i) {
    testcfg::PlaneCase c = testcfg::random_plane(rng, 1e-9, 1.5);
    if (i % 4 == 0) {  // horizon on the cone's rim, within a hair
      const double a = c.cone.half_angle, h = -a * (1 + rng.uniform(-1e-12, 1e-12));
      const double phi = rng.uniform(0, 2 * M_PI);
      const Vec3 m = c.cone.frame.to_world({std::cos(h) * std::cos(phi), std::cos(h) * std::sin(phi), std::sin(h)});
      c.point = c.cone.apex + m * rng.log_uniform(1e-4, 1e7);
      c.normal = rng.chance(0.5) ? m : -m;
    }
    ++total;
    if (inout_plane(c.cone, c.point, c.normal)) continue;
    ++rejected;
    for (CoverageMethod m : {CoverageMethod::exact, CoverageMethod::approx})
      EXPECT_EQ(coverage_plane(c.cone, c.point, c.normal, m).fraction, 0.0)
          << "config " << i << " (" << c.kind << ") a=" << c.cone.half_angle;
  }
  std::printf("inout_plane rejected %d of %d\n", rejected, total);
  EXPECT_GT(rejected, total / 20);
}

TEST(CoverageInout, PolygonTestIsConservative) {
  testcfg::Rng rng(53);
  int rejected = 0, total = 0;
  for (int i = 0; i < 20000; ++i) {
    testcfg::PolygonCase c = testcfg::random_polygon(rng, 1e-9, 1.5);
    if (i % 3 == 0) {
      // Shift the polygon sideways so that many miss (and some barely touch) the cone.
      const Vec3 shift = c.cone.frame.u * (rng.uniform(0, 3) * length(c.v[0] - c.cone.apex) * c.cone.tan_a);
      for (Vec3& p : c.v) p += shift;
    }
    ++total;
    const Bound b = polygon_bound(c.v);
    if (inout_polygon(c.cone, b.center, b.radius, c.v[0], b.normal)) continue;
    ++rejected;
    for (CoverageMethod m : {CoverageMethod::exact, CoverageMethod::approx})
      EXPECT_EQ(coverage_polygon(c.cone, c.v.data(), static_cast<int>(c.v.size()), m).fraction, 0.0)
          << "config " << i << " (" << c.kind << ") a=" << c.cone.half_angle;
  }
  std::printf("inout_polygon rejected %d of %d\n", rejected, total);
  EXPECT_GT(rejected, total / 20);
}

TEST(CoverageInout, SpecialPlacements) {
  const ConeFrame cone = testcfg::make_cone(0.01, {1, 2, 3}, normalize(Vec3{1, 0, 1}));
  const Vec3 w = cone.frame.w, u = cone.frame.u;
  // Apex inside a sphere; a sphere behind the apex; one touching the apex from behind.
  EXPECT_TRUE(inout_sphere(cone, cone.apex + u * 0.5, 1.0));
  EXPECT_FALSE(inout_sphere(cone, cone.apex - w * 5.0, 1.0));
  EXPECT_TRUE(inout_sphere(cone, cone.apex - w * 1.0, 1.0));
  // A plane the axis leaves but the rim reaches (wide cone): the paper's "axis hit behind
  // the origin" would reject it.
  const ConeFrame wide = testcfg::make_cone(1.0, {0, 0, 0}, {0, 0, 1});
  const Vec3 n = normalize(Vec3{std::cos(-0.5), 0, std::sin(-0.5)});
  EXPECT_TRUE(inout_plane(wide, n * 3.0, n));
  EXPECT_GT(coverage_plane(wide, n * 3.0, n, CoverageMethod::exact).fraction, 0.0);
}

}  // namespace
}  // namespace ct
