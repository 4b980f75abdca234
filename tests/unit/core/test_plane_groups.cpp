// Plane groups must be conservative: every pair of polygons that may merge into one hit
// (coplanar_same_material) shares a group, so skipping the exact test across groups never
// changes a hit list.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/plane_groups.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

constexpr double kPi = 3.14159265358979323846;

void orthonormal(const Vec3& n, Vec3* u, Vec3* v) {
  const Vec3 a = std::fabs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  *u = normalize(cross(n, a));
  *v = cross(n, *u);
}

// A triangle with first vertex `corner` in the plane through it with normal n (reversed
// winding when `flip`, so its Newell normal is -n).
void add_triangle(Scene& s, const Vec3& corner, const Vec3& n, double size, bool flip, uint32_t material = 0) {
  Vec3 u, v;
  orthonormal(n, &u, &v);
  const Vec3 b = corner + u * size, c = corner + v * size;
  if (flip) {
    test::add_polygon(s, {corner, c, b}, material);
  } else {
    test::add_polygon(s, {corner, b, c}, material);
  }
}

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return normalize(Vec3{g(rng), g(rng), g(rng)});
}

TEST(PlaneGroups, EveryMergeablePairSharesAGroup) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> unit(0, 1), coord(-20, 20);
  Scene s = test::empty_scene(8);
  const Vec3 sign_direction = normalize(Vec3{1, 2, 3});
  for (int pair = 0; pair < 3000; ++pair) {
    Vec3 n = random_unit(rng);
    if (pair % 3 == 0) {
      // Nearly perpendicular to the direction normals are turned towards, where two nearly
      // parallel normals may be turned opposite ways.
      n = normalize(normalize(cross(sign_direction, n)) + sign_direction * ((unit(rng) - 0.5) * 4e-5));
    } else if (pair % 3 == 1 && pair % 5 == 0) {
      // Where one of the pair is turned by its sign and the other enters both ways.
      n = normalize(normalize(cross(sign_direction, n)) + sign_direction * (1e-3 + (unit(rng) - 0.5) * 1e-4));
    }
    if (pair % 7 == 0) n = Vec3{0, 0, pair % 2 ? 1.0 : -1.0};  // axis-aligned, on cell boundaries
    // The partner tilts by up to 4.4e-5 rad (|cos| >= 1 - 9.7e-10) about the shared corner.
    Vec3 u, v;
    orthonormal(n, &u, &v);
    const double tilt = 4.4e-5 * unit(rng), turn = 2 * kPi * unit(rng);
    const Vec3 m = normalize(n + (u * std::cos(turn) + v * std::sin(turn)) * tilt);
    const Vec3 corner{coord(rng), coord(rng), coord(rng)};
    const double size = 0.01 + 5 * unit(rng);
    add_triangle(s, corner, n, size, false);
    add_triangle(s, corner, m, size * (0.5 + unit(rng)), pair % 2 == 1);
  }
  for (int k = 0; k < 500; ++k) add_triangle(s, {coord(rng), coord(rng), coord(rng)}, random_unit(rng), 1, false);
  s.finalize();
  const uint32_t first = static_cast<uint32_t>(s.spheres.size());
  int mergeable = 0, grouped = 0;
  for (uint32_t a = 0; a < s.polygons.size(); ++a) {
    grouped += s.polygons[a].plane_group != kNoPlaneGroup;
    for (uint32_t b = a + 1; b < s.polygons.size(); ++b) {
      if (!coplanar_same_material(s, first + a, first + b)) continue;
      ++mergeable;
      ASSERT_NE(s.polygons[a].plane_group, kNoPlaneGroup) << "polygon " << a << " with " << b;
      ASSERT_EQ(s.polygons[a].plane_group, s.polygons[b].plane_group) << "polygons " << a << " and " << b;
      ASSERT_TRUE(may_merge(s, first + a, first + b));
    }
  }
  EXPECT_GT(mergeable, 2900);  // the construction makes (nearly) every pair mergeable
  EXPECT_LT(grouped, 6200);    // most of the 500 random triangles merge with nothing
}

TEST(PlaneGroups, CurvedTessellationsHaveNoGroupsAndFlatOnesShareOne) {
  Scene s = test::empty_scene(8);
  Material red;
  red.name = "red";
  s.materials.push_back(red);
  // A 15-facet cylinder: no two facets are parallel. (With an even count, opposite facets
  // are: they share a group, and the exact test tells them apart.)
  for (int i = 0; i < 15; ++i) {
    const double a0 = 2 * kPi * i / 15, a1 = 2 * kPi * (i + 1) / 15;
    const Vec3 p0{std::cos(a0), std::sin(a0), 0}, p1{std::cos(a1), std::sin(a1), 0};
    test::add_polygon(s, {p0, p1, p1 + Vec3{0, 0, 3}, p0 + Vec3{0, 0, 3}});
  }
  // Polygons 15-30 and 31-46: two tiled floors of two materials, and one tile of the first at another height.
  for (uint32_t material : {0u, 1u})
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        const double z = -1.0 - material;
        test::add_polygon(
            s, {{i + 0.0, j + 0.0, z}, {i + 1.0, j + 0.0, z}, {i + 1.0, j + 1.0, z}, {i + 0.0, j + 1.0, z}},
            material);
      }
  test::add_polygon(s, {{0, 0, 7}, {1, 0, 7}, {1, 1, 7}}, 0);
  s.finalize();
  for (int i = 0; i < 15; ++i) EXPECT_EQ(s.polygons[i].plane_group, kNoPlaneGroup) << "facet " << i;
  const uint32_t floor0 = s.polygons[15].plane_group, floor1 = s.polygons[31].plane_group;
  EXPECT_NE(floor0, kNoPlaneGroup);
  EXPECT_NE(floor1, kNoPlaneGroup);
  EXPECT_NE(floor0, floor1);
  for (int k = 0; k < 16; ++k) {
    EXPECT_EQ(s.polygons[15 + k].plane_group, floor0);
    EXPECT_EQ(s.polygons[31 + k].plane_group, floor1);
  }
  // Parallel at another height: the same group, and the exact test tells them apart.
  const uint32_t first = static_cast<uint32_t>(s.spheres.size());
  EXPECT_EQ(s.polygons[47].plane_group, floor0);
  EXPECT_TRUE(may_merge(s, first + 15, first + 16));
  EXPECT_FALSE(may_merge(s, first + 15, first + 47));
}

}  // namespace
}  // namespace ct
