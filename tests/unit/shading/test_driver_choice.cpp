// --driver auto (shading/driver_choice.h): a few large primitives go to Warnock, a fine
// mesh under a fat-ray accelerator to per-pixel culling, a named driver is kept, and the
// image is the same whichever it picks.
#include <gtest/gtest.h>

#include <cmath>

#include "shading/driver_choice.h"
#include "shading/integrator.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

struct Rendered {
  DriverChoice choice;
  RenderResult result;
};

Rendered render_with(const Scene& scene, AccelKind kind, Driver driver, RenderMode mode = RenderMode::cone) {
  RenderOptions o;
  o.width = scene.camera.width;
  o.height = scene.camera.height;
  o.driver = driver;
  o.mode = mode;
  o.spp = 4;
  const Camera cam = make_camera(scene, o);
  const std::unique_ptr<Accel> accel = make_accel(kind, scene, {cam.eye(), cam.tan_spread()});
  const RenderSetup setup(scene, *accel, cam, o);
  return {choose_driver(setup), render(setup, nullptr)};
}

// Three spheres that fill most of a 64x64 image: Warnock hands a pixel about one candidate,
// per-pixel brute force all three.
Scene few_large_spheres() {
  Scene s = test::empty_scene(64);
  test::add_sphere(s, {-1.2, 0, 0}, 1.0);
  test::add_sphere(s, {1.2, 0, 0}, 1.0);
  test::add_sphere(s, {0, 1.2, -1}, 1.0);
  s.finalize();
  return s;
}

// A bumpy grid of 2 x 24 x 24 triangles filling most of a 64x64 image, each quad about 2.5
// pixels across: a leaf block of 4x4 pixels inherits a dozen triangles, a pixel's fat ray
// touches a few.
Scene fine_mesh() {
  Scene s = test::empty_scene(64);
  test::add_triangle_grid(s, 24, 2.5, [](double x, double y) { return 0.2 * std::sin(3 * x) * std::cos(2 * y); });
  s.finalize();
  return s;
}

TEST(DriverChoice, FewLargePrimitivesGoToWarnock) {
  const Rendered r = render_with(few_large_spheres(), AccelKind::brute, Driver::automatic);
  EXPECT_EQ(r.choice.driver, Driver::warnock) << r.choice.why;
  EXPECT_DOUBLE_EQ(r.choice.pixel_candidates_per_pixel, 3.0);  // brute force: every primitive
  EXPECT_LT(r.choice.warnock_candidates_per_pixel, 1.5);
  EXPECT_GT(r.choice.sampled_pixels, 0u);
  EXPECT_EQ(r.result.driver.driver, Driver::warnock);
  EXPECT_GT(r.result.warnock.blocks, 0u);
}

TEST(DriverChoice, FineMeshUnderFatRaysGoesPerPixel) {
  const Rendered r = render_with(fine_mesh(), AccelKind::embree_fatray, Driver::automatic);
  EXPECT_EQ(r.choice.driver, Driver::pixels) << r.choice.why;
  EXPECT_GT(r.choice.warnock_candidates_per_pixel, kWarnockMaxListRatio * r.choice.pixel_candidates_per_pixel);
  EXPECT_EQ(r.result.driver.driver, Driver::pixels);
  EXPECT_EQ(r.result.warnock.blocks, 0u);
  double alpha = 0;  // the mesh fills most of the image
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) alpha += r.result.film.pixel(x, y)[kA] / (64.0 * 64.0);
  EXPECT_GT(alpha, 0.8);
}

TEST(DriverChoice, ANamedDriverIsKeptAndRayModeRendersPerPixel) {
  const Scene s = few_large_spheres();
  const Rendered pixels = render_with(s, AccelKind::brute, Driver::pixels);
  EXPECT_EQ(pixels.choice.driver, Driver::pixels);
  EXPECT_EQ(pixels.choice.sampled_pixels, 0u);  // nothing estimated
  EXPECT_EQ(pixels.result.warnock.blocks, 0u);
  const Rendered warnock = render_with(fine_mesh(), AccelKind::embree_fatray, Driver::warnock);
  EXPECT_EQ(warnock.result.driver.driver, Driver::warnock);
  const Rendered ray = render_with(s, AccelKind::brute, Driver::automatic, RenderMode::ray);
  EXPECT_EQ(ray.result.driver.driver, Driver::pixels);
}

// The choice changes the time only: auto's image equals both named drivers' (to the 1e-6
// test_warnock allows between the two paths).
TEST(DriverChoice, TheImageDoesNotDependOnTheDriver) {
  for (const Scene& s : {few_large_spheres(), fine_mesh()}) {
    const Film a = render_with(s, AccelKind::embree_fatray, Driver::automatic).result.film;
    for (Driver d : {Driver::pixels, Driver::warnock}) {
      const Film b = render_with(s, AccelKind::embree_fatray, d).result.film;
      double worst = 0;
      for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x)
          for (int c = 0; c < 4; ++c) worst = std::max(worst, double(std::fabs(a.pixel(x, y)[c] - b.pixel(x, y)[c])));
      EXPECT_LE(worst, 1e-6) << name_of(d);
    }
  }
}

}  // namespace
}  // namespace ct
