// Render tests: the alpha channel of small scenes in cone mode against ray mode at high
// spp over the same footprint (the same cap of directions per pixel): the mean absolute
// alpha error must stay within 0.01.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "accel/accel.h"
#include "shading/integrator.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

struct AlphaError {
  double mean = 0, max = 0;
};

AlphaError alpha_error(const Scene& scene, RenderOptions cone_opts, int ref_spp = 1024) {
  const std::unique_ptr<Accel> accel = make_brute_force_accel(scene);
  cone_opts.mode = RenderMode::cone;
  RenderOptions ray_opts = cone_opts;
  ray_opts.mode = RenderMode::ray;
  ray_opts.spp = ref_spp;
  const RenderResult cone = render_pixels({scene, *accel, cone_opts}, nullptr);
  const RenderResult ray = render_pixels({scene, *accel, ray_opts}, nullptr);
  AlphaError e;
  const int w = cone.film.width(), h = cone.film.height();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double d = std::fabs(cone.film.pixel(x, y)[kA] - ray.film.pixel(x, y)[kA]);
      e.mean += d;
      e.max = std::max(e.max, d);
    }
  e.mean /= w * h;
  return e;
}

RenderOptions small(int res) {
  RenderOptions o;
  o.width = res;
  o.height = res;
  o.shadows = false;
  return o;
}

TEST(RenderAlpha, SpheresOfEverySizeDownToSubPixel) {
  // 32 x 32 pixels over a 30 degree view at distance 10: a pixel is ~0.168 units wide.
  Scene s = test::empty_scene(32, 10, 30);
  const double px = 2 * std::tan(M_PI / 12) / 32 * 10;
  const double radii[] = {0.1, 0.25, 0.5, 1.0, 2.5, 6.0};  // in pixels
  for (int i = 0; i < 6; ++i) test::add_sphere(s, {(-2.2 + 0.9 * i) * 1.0, (i % 2 ? 1.2 : -1.0), 0}, radii[i] * px);
  test::add_sphere(s, {0.3, 0.2, -1}, 1.3);  // a big one behind, partly covered
  s.finalize();
  for (Footprint f : {Footprint::paper, Footprint::half_pixel}) {
    RenderOptions o = small(32);
    o.footprint = f;
    const AlphaError e = alpha_error(s, o);
    std::printf("spheres (%s): mean |alpha error| %.5f, max %.5f\n", name_of(f), e.mean, e.max);
    EXPECT_LE(e.mean, 0.01);
  }
}

TEST(RenderAlpha, AbuttingTrianglesHaveNoCracks) {
  // A bent grid of 2 x 8 x 8 triangles, tilted: every interior pixel is covered, and the
  // mask compositor sees no background through the shared edges.
  Scene s = test::empty_scene(32, 10, 30);
  test::add_triangle_grid(s, 8, 1.6, [](double x, double y) { return 0.25 * x * x + 0.3 * y; });
  s.finalize();
  const AlphaError mask = alpha_error(s, small(32));
  RenderOptions scalar = small(32);
  scalar.composite = CompositeMethod::scalar;
  const AlphaError paper = alpha_error(s, scalar);
  std::printf("abutting triangles: mask %.5f (max %.5f), scalar %.5f (max %.5f)\n", mask.mean, mask.max, paper.mean,
              paper.max);
  EXPECT_LE(mask.mean, 0.01);
  EXPECT_GT(paper.mean, mask.mean);  // the paper's scalar compositing leaks at shared edges
}

TEST(RenderAlpha, SliversAgainstRays) {
  Scene s = test::empty_scene(32, 10, 30);
  for (int i = 0; i < 8; ++i) {
    const double y = -2.0 + 0.5 * i, w = 0.005 + 0.01 * i;  // 0.03 .. 0.45 pixels wide
    test::add_polygon(s, {{-2.4, y, 0}, {2.4, y + 0.3, 0}, {2.4, y + 0.3 + w, 0}});
  }
  s.finalize();
  const AlphaError e = alpha_error(s, small(32));
  std::printf("slivers: mean |alpha error| %.5f, max %.5f\n", e.mean, e.max);
  EXPECT_LE(e.mean, 0.01);
}

TEST(RenderAlpha, TessellatedDiskComesOutSolid) {
  Scene s = test::empty_scene(32, 10, 30);
  test::add_disk_fan(s, 2.2, 64, {0.05, -0.03, 0});
  s.finalize();
  const std::unique_ptr<Accel> accel = make_brute_force_accel(s);
  const RenderResult r = render_pixels({s, *accel, small(32)}, nullptr);
  const Camera cam = make_camera(s, small(32));
  int interior = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      // Pixels whose whole cone lies well inside the disk.
      const Vec3 d = cam.direction(x, y);
      const Vec3 p = cam.eye() + d * (-cam.eye().z / d.z);
      if (std::hypot(p.x - 0.05, p.y + 0.03) > 1.8) continue;
      ++interior;
      EXPECT_NEAR(r.film.pixel(x, y)[kA], 1.0, 1e-9) << x << "," << y;
    }
  EXPECT_GT(interior, 300);
  const AlphaError e = alpha_error(s, small(32));
  std::printf("tessellated disk: mean |alpha error| %.5f, max %.5f\n", e.mean, e.max);
  EXPECT_LE(e.mean, 0.01);
}

TEST(RenderAlpha, PlaneToTheHorizon) {
  Scene s = test::empty_scene(32, 10, 30);
  s.camera.from = {0, -10, 1};
  s.camera.at = {0, 0, 1};
  s.camera.up = {0, 0, 1};
  test::add_plane(s, {0, 0, 0}, {0, 0, 1});
  test::add_sphere(s, {0.5, 3, 1}, 0.7);
  s.finalize();
  const AlphaError e = alpha_error(s, small(32));
  std::printf("plane and horizon: mean |alpha error| %.5f, max %.5f\n", e.mean, e.max);
  EXPECT_LE(e.mean, 0.01);
}

}  // namespace
}  // namespace ct
