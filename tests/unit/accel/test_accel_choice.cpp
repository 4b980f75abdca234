// What `--accel auto` picks (choose_accel): brute force for a handful of primitives, the
// cone BVH for thumbnails of mesh scenes (cones wider than most polygons), fat rays
// otherwise; and the statistic it reads.
#include <gtest/gtest.h>

#include <string>

#include "accel/accel.h"
#include "shading/integrator.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

CullingHints hints_at(const Scene& s, int res) {
  RenderOptions o;
  o.width = o.height = res;
  const Camera cam = make_camera(s, o);
  return {cam.eye(), cam.tan_spread()};
}

Scene spd(const char* name) { return load_scene(std::string(CT_SHARED_DIR) + "/spd/" + name + ".nff"); }

TEST(AccelChoice, FatteningIsTheConeRadiusOverThePolygonsSize) {
  Scene s = test::empty_scene(64, 10.0);
  // Triangles of bounding radius 0.5 at distance 10 from the eye and 20 from it.
  for (int i = 0; i < 3; ++i) test::add_polygon(s, {{-0.5, 0, 0}, {0.5, 0, 0}, {0, 0.001, 0}});
  for (int i = 0; i < 2; ++i) test::add_polygon(s, {{-0.5, 0, -10}, {0.5, 0, -10}, {0, 0.001, -10}});
  s.finalize();
  const CullingHints h{{0, 0, 10}, 0.01};
  ASSERT_NEAR(s.polygons[0].bound_radius, 0.5, 1e-3);
  EXPECT_NEAR(median_polygon_fattening(s, h), 0.01 * 10 / 0.5, 1e-3);  // the median: 3 near, 2 far
  EXPECT_EQ(median_polygon_fattening(test::empty_scene(8), h), 0.0);
}

TEST(AccelChoice, ThumbnailsOfMeshesTakeTheConeBVH) {
  const Scene tetra = spd("tetra"), tree = spd("tree"), balls = spd("balls");
  EXPECT_EQ(choose_accel(tetra, hints_at(tetra, 33)).kind, AccelKind::embree_box);
  EXPECT_EQ(choose_accel(tetra, hints_at(tetra, 513)).kind, AccelKind::embree_fatray);
  EXPECT_EQ(choose_accel(tree, hints_at(tree, 129)).kind, AccelKind::embree_box);
  EXPECT_EQ(choose_accel(tree, hints_at(tree, 513)).kind, AccelKind::embree_fatray);
  // Spheres fatten cheaply: fat rays however wide the cones.
  EXPECT_EQ(choose_accel(balls, hints_at(balls, 17)).kind, AccelKind::embree_fatray);
  const AccelChoice c = choose_accel(tetra, hints_at(tetra, 33));
  EXPECT_NE(c.why.find("fattening"), std::string::npos) << c.why;
  const std::unique_ptr<Accel> a = make_accel(AccelKind::automatic, tetra, hints_at(tetra, 33));
  EXPECT_EQ(a->kind(), AccelKind::embree_box);
  EXPECT_NE(a->build_info().description.find("chosen by auto"), std::string::npos) << a->build_info().description;
}

TEST(AccelChoice, AHandfulOfPrimitivesTakesBruteForce) {
  Scene s = test::empty_scene(64);
  for (int i = 0; i < 16; ++i) test::add_sphere(s, {i * 0.1, 0, 0}, 0.05);
  s.finalize();
  EXPECT_EQ(choose_accel(s, hints_at(s, 64)).kind, AccelKind::brute);
  test::add_sphere(s, {2, 0, 0}, 0.05);
  s.finalize();
  EXPECT_EQ(choose_accel(s, hints_at(s, 64)).kind, AccelKind::embree_fatray);
}

}  // namespace
}  // namespace ct
