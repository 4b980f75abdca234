#include <gtest/gtest.h>

#include <cmath>

#include "core/camera.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

TEST(Camera, NffPixelWidthSpansPixelCentres) {
  CameraSpec c;
  c.from = {0, 0, 0};
  c.at = {0, 0, -1};
  c.up = {0, 1, 0};
  c.fov_deg = 45;
  c.fov_convention = FovConvention::pixel_centers;
  c.width = c.height = 513;
  const Camera cam(c, 0, 0, Footprint::paper);
  EXPECT_NEAR(cam.pixel_width(), 2 * std::tan(M_PI / 8) / 512, 1e-15);
  // NFF: the angle spans the centres of the outer pixel columns.
  const Vec3 left = cam.direction(0, 256), right = cam.direction(512, 256);
  EXPECT_NEAR(std::acos(dot(left, right)), M_PI / 4, 1e-12);
  // The centre pixel looks exactly at `at`.
  const Vec3 mid = cam.direction(256, 256);
  EXPECT_NEAR(mid.z, -1.0, 1e-15);
}

TEST(Camera, PaperFootprintRadiusIsOnePixelAtTheScreen) {
  Scene s = test::empty_scene(100, 10, 30);
  const Camera paper(s.camera, 0, 0, Footprint::paper);
  EXPECT_NEAR(paper.pixel_width(), 2 * std::tan(M_PI / 12) / 100, 1e-15);
  EXPECT_DOUBLE_EQ(paper.tan_spread(), paper.pixel_width());
  const Camera half(s.camera, 0, 0, Footprint::half_pixel);
  EXPECT_DOUBLE_EQ(half.tan_spread(), 0.5 * paper.pixel_width());
  const Camera area(s.camera, 0, 0, Footprint::equal_area);
  EXPECT_NEAR(M_PI * area.tan_spread() * area.tan_spread(), paper.pixel_width() * paper.pixel_width(), 1e-18);
}

TEST(Camera, ResolutionOverrideKeepsTheFieldOfView) {
  Scene s = test::empty_scene(100, 10, 30);
  const Camera cam(s.camera, 300, 200, Footprint::paper);
  EXPECT_EQ(cam.width(), 300);
  EXPECT_EQ(cam.height(), 200);
  EXPECT_NEAR(cam.pixel_width(), 2 * std::tan(M_PI / 12) / 300, 1e-15);
}

TEST(Camera, BlockConeEnclosesEveryPixelCone) {
  Scene s = test::empty_scene(64, 10, 50);
  const Camera cam(s.camera, 0, 0, Footprint::paper);
  const int blocks[][4] = {{0, 0, 64, 64}, {0, 0, 1, 1}, {5, 7, 13, 30}, {60, 0, 64, 4}, {31, 31, 33, 33}};
  for (const auto& b : blocks) {
    const Cone block = cam.block_cone(b[0], b[1], b[2], b[3]);
    const double block_a = std::atan(block.tan_spread);
    for (int y = b[1]; y < b[3]; ++y)
      for (int x = b[0]; x < b[2]; ++x) {
        const Cone px = cam.primary_cone(x, y);
        const double sep = std::atan2(length(cross(block.dir, px.dir)), dot(block.dir, px.dir));
        EXPECT_LE(sep + std::atan(px.tan_spread), block_a * (1 + 1e-12)) << x << "," << y;
      }
  }
}

}  // namespace
}  // namespace ct
