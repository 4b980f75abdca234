#include <gtest/gtest.h>

#include <random>

#include "core/geometry/ray_intersect.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

TEST(RayIntersect, SphereFromOutsideAndInside) {
  Scene s = test::empty_scene(8);
  test::add_sphere(s, {0, 0, 0}, 2);
  s.finalize();
  RayHit h;
  ASSERT_TRUE(intersect_primitive(s, 0, Ray{{0, 0, 10}, {0, 0, -1}, 0, INFINITY}, &h));
  EXPECT_NEAR(h.t, 8, 1e-12);
  EXPECT_NEAR(h.normal.z, 1, 1e-12);
  RayHit in;
  ASSERT_TRUE(intersect_primitive(s, 0, Ray{{0, 0, 0}, {0, 0, -1}, 0, INFINITY}, &in));
  EXPECT_NEAR(in.t, 2, 1e-12);
  EXPECT_NEAR(in.normal.z, 1, 1e-12);  // faces the viewer inside
}

TEST(RayIntersect, InsideVisibleSphereShowsItsFarSide) {
  Scene s = test::empty_scene(8);
  test::add_sphere(s, {0, 0, 0}, 2);
  s.spheres[0].inside_visible = true;
  s.finalize();
  RayHit h;
  ASSERT_TRUE(intersect_primitive(s, 0, Ray{{0, 0, 10}, {0, 0, -1}, 0, INFINITY}, &h));
  EXPECT_NEAR(h.t, 12, 1e-12);
}

TEST(RayIntersect, FarSphereKeepsPrecision) {
  // A unit sphere 1e7 away: the naive b^2 - c discriminant loses every digit.
  Scene s = test::empty_scene(8);
  test::add_sphere(s, {0, 0, -1e7}, 1);
  s.finalize();
  RayHit h;
  ASSERT_TRUE(intersect_primitive(s, 0, Ray{{0, 0, 0}, {0, 0, -1}, 0, INFINITY}, &h));
  EXPECT_NEAR(h.t, 1e7 - 1, 1e-6);
  RayHit miss;
  EXPECT_FALSE(intersect_primitive(s, 0, Ray{{0, 0, 0}, normalize(Vec3{1.01e-7, 0, -1}), 0, INFINITY}, &miss));
}

TEST(RayIntersect, NonConvexPolygonByWinding) {
  Scene s = test::empty_scene(8);
  // An L shape: the notch at (1.5, 1.5) is outside.
  test::add_polygon(s, {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}});
  s.finalize();
  auto hits = [&](double x, double y) {
    RayHit h;
    return intersect_primitive(s, 0, Ray{{x, y, 5}, {0, 0, -1}, 0, INFINITY}, &h);
  };
  EXPECT_TRUE(hits(0.5, 0.5));
  EXPECT_TRUE(hits(1.5, 0.5));
  EXPECT_TRUE(hits(0.5, 1.5));
  EXPECT_FALSE(hits(1.5, 1.5));
  EXPECT_FALSE(hits(-0.1, 0.5));
}

TEST(RayIntersect, SharedEdgesAreWatertight) {
  // Rays aimed exactly at the shared edges of a bent triangle grid never slip through.
  Scene s = test::empty_scene(8);
  test::add_triangle_grid(s, 6, 1.0, [](double x, double y) { return 0.3 * x * x - 0.2 * y; });
  s.finalize();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  int misses = 0;
  for (int k = 0; k < 20000; ++k) {
    const uint32_t tri = static_cast<uint32_t>(rng() % s.polygons.size());
    const Polygon& p = s.polygons[tri];
    const int e = static_cast<int>(rng() % 3);
    const Vec3 a = s.vertices[p.first + e], b = s.vertices[p.first + (e + 1) % 3];
    const Vec3 target = a + (b - a) * u(rng);
    if (std::fabs(target.x) >= 0.999 || std::fabs(target.y) >= 0.999) continue;  // the grid's border
    const Vec3 origin{u(rng) * 4 - 2, u(rng) * 4 - 2, 5};
    const Ray ray{origin, normalize(target - origin), 0, INFINITY};
    RayHit h;
    bool any = false;
    for (uint32_t prim = 0; prim < s.prim_count(); ++prim) any |= intersect_primitive(s, prim, ray, &h);
    misses += !any;
  }
  EXPECT_EQ(misses, 0);
}

TEST(RayIntersect, SelfOcclusion) {
  Scene s = test::empty_scene(8);
  test::add_sphere(s, {0, 0, 0}, 1);
  test::add_polygon(s, {{-1, -1, -3}, {1, -1, -3}, {0, 1, -3}});
  s.finalize();
  // Leaving the sphere's top toward a light above: not blocked by itself.
  EXPECT_FALSE(occludes(s, 0, Ray{{0, 0, 1}, {0, 0, 1}, 0, 10}, 0));
  // Leaving its top toward a light below, through the sphere: blocked by itself.
  EXPECT_TRUE(occludes(s, 0, Ray{{0, 0, 1}, {0, 0, -1}, 0, 10}, 0));
  // A planar primitive never blocks its own point.
  EXPECT_FALSE(occludes(s, 1, Ray{{0, 0, -3}, {0, 0, 1}, 0, 10}, 1));
  EXPECT_TRUE(occludes(s, 1, Ray{{0, 0, -5}, {0, 0, 1}, 0, 10}, 0));
}

}  // namespace
}  // namespace ct
