// The checker texture's layout (shading/texture.h) at chosen world points, against the rule
// scenes/FORMAT.md states, and the Phong clamp's exponent against its formula.
#include <gtest/gtest.h>

#include <cmath>

#include "shading/phong.h"
#include "shading/texture.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

const Vec3 kFirst{1, 0, 0}, kSecond{0, 0, 1};

// A scene with one checker material (squares of `size`) on a plane.
Scene checker_plane(Vec3 normal, double size, Vec3 point = {0, 0, 0}) {
  Scene s = test::empty_scene(8);
  s.materials[0].checker = CheckerTexture{{kFirst, kSecond}, size};
  test::add_plane(s, point, normal);
  return s;
}

Vec3 plane_albedo(const Scene& s, const Vec3& p) { return albedo(s, s.materials[0], s.first_plane(), p); }

void expect_vec(const Vec3& a, const Vec3& b) {
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.z, b.z);
}

TEST(CheckerTexture, AxesOfCoordinateNormalsAreTheOtherTwoAxes) {
  const PlaneAxes z = checker_axes({0, 0, 1}), zr = checker_axes({0, 0, -1});
  const PlaneAxes x = checker_axes({1, 0, 0}), y = checker_axes({0, -1, 0});
  expect_vec(z.u, {1, 0, 0});
  expect_vec(z.v, {0, 1, 0});
  expect_vec(zr.u, {1, 0, 0});  // the reverse plane: the same board
  expect_vec(zr.v, {0, 1, 0});
  expect_vec(x.u, {0, 1, 0});
  expect_vec(x.v, {0, 0, 1});
  expect_vec(y.u, {1, 0, 0});
  expect_vec(y.v, {0, 0, 1});
}

TEST(CheckerTexture, AxesOfATiltedNormalAreOrthonormalInThePlane) {
  const Vec3 n = normalize(Vec3{0.3, -0.5, 0.8});  // z dominant: u from x, v from y
  const PlaneAxes a = checker_axes(n);
  EXPECT_NEAR(dot(a.u, n), 0, 1e-15);
  EXPECT_NEAR(dot(a.v, n), 0, 1e-15);
  EXPECT_NEAR(dot(a.u, a.v), 0, 1e-15);
  EXPECT_NEAR(length(a.u), 1, 1e-15);
  EXPECT_NEAR(length(a.v), 1, 1e-15);
  // u is the x axis projected into the plane (in the span of x and n); v leans toward +y.
  EXPECT_NEAR(dot(cross(Vec3{1, 0, 0}, n), a.u), 0, 1e-15);
  EXPECT_GT(a.u.x, 0);
  EXPECT_GT(a.v.y, 0);
}

TEST(CheckerTexture, ParityAtWorldPointsOnAFloor) {
  const Scene s = checker_plane({0, 0, 1}, 1);
  // (floor(x) + floor(y)) even: the first colour.
  expect_vec(plane_albedo(s, {0.5, 0.5, 0}), kFirst);
  expect_vec(plane_albedo(s, {1.5, 0.5, 0}), kSecond);
  expect_vec(plane_albedo(s, {1.5, 1.5, 0}), kFirst);
  expect_vec(plane_albedo(s, {-0.5, 0.5, 0}), kSecond);  // floor(-0.5) = -1
  expect_vec(plane_albedo(s, {-0.5, -0.5, 0}), kFirst);
  expect_vec(plane_albedo(s, {-2.5, 7.25, 0}), kFirst);  // -3 + 7
  expect_vec(plane_albedo(s, {-2.5, 6.25, 0}), kSecond);
  expect_vec(plane_albedo(s, {0, 0, 0}), kFirst);  // a square holds its lower edges
  expect_vec(plane_albedo(s, {1, 0, 0}), kSecond);
  expect_vec(plane_albedo(s, {1e12 + 0.5, 0.5, 0}), kFirst);
  expect_vec(plane_albedo(s, {1e12 + 1.5, 0.5, 0}), kSecond);
}

TEST(CheckerTexture, SizeScalesTheSquares) {
  const Scene s = checker_plane({0, 0, 1}, 0.25);
  expect_vec(plane_albedo(s, {0.3, 0.1, 0}), kSecond);  // squares (1, 0)
  expect_vec(plane_albedo(s, {0.6, 0.3, 0}), kSecond);  // (2, 1)
  expect_vec(plane_albedo(s, {0.6, 0.6, 0}), kFirst);   // (2, 2)
}

TEST(CheckerTexture, AWallUsesYAndZ) {
  const Scene s = checker_plane({-1, 0, 0}, 1, {3, 0, 0});
  // The plane's own point does not move the board: only the world origin's projection does.
  expect_vec(plane_albedo(s, {3, 0.5, 1.5}), kSecond);  // (y, z) squares (0, 1)
  expect_vec(plane_albedo(s, {3, 1.5, 1.5}), kFirst);   // (1, 1)
}

TEST(CheckerTexture, PolygonsUseTheirPlaneAndSpheresTheMaterialColour) {
  Scene s = test::empty_scene(8);
  s.materials[0].checker = CheckerTexture{{kFirst, kSecond}, 1};
  test::add_sphere(s, {0, 0, 0}, 1);
  test::add_polygon(s, {{-4, -4, 2}, {4, -4, 2}, {4, 4, 2}, {-4, 4, 2}});
  s.finalize();
  const Material& m = s.materials[0];
  expect_vec(albedo(s, m, s.first_polygon(), {0.5, 0.5, 2}), kFirst);
  expect_vec(albedo(s, m, s.first_polygon(), {-0.5, 0.5, 2}), kSecond);
  expect_vec(albedo(s, m, 0, {0.5, 0.5, 1}), m.color);
  Material plain = m;
  plain.checker.reset();
  expect_vec(albedo(s, plain, s.first_polygon(), {-0.5, 0.5, 2}), plain.color);
}

// clamp_phong_exponent: (1.18 / (2 spread))^2, clamped to [1, shine]; no spread, no clamp.
TEST(PhongClamp, ExponentFollowsItsFormula) {
  EXPECT_EQ(clamp_phong_exponent(50, 0), 50);
  EXPECT_EQ(clamp_phong_exponent(50, -1), 50);
  const double spread = 0.1;
  const double expected = (1.18 / 0.2) * (1.18 / 0.2);  // 34.81
  EXPECT_NEAR(clamp_phong_exponent(1000, spread), expected, 1e-12);
  EXPECT_NEAR(clamp_phong_exponent(1e4, 0.01), 3481, 1e-9);
  EXPECT_EQ(clamp_phong_exponent(20, spread), 20);  // the material's exponent is below the limit
  EXPECT_EQ(clamp_phong_exponent(1000, 2.0), 1);    // a limit under 1 stops at 1
}

}  // namespace
}  // namespace ct
