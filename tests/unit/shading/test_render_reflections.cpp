// Mirror reflections rendered: against a closed form (a mirror ball under a uniform sky
// shows the sky times its reflectance), against ray mode at many rays (a flat mirror and a
// dull one reflecting a lit ball), and at the extremes (two facing mirrors, past the depth
// and contribution limits). The optics of one reflected cone are tested on their own in
// tests/unit/core/geometry/test_cone_optics.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "accel/accel.h"
#include "shading/integrator.h"
#include "tests/unit/film_compare.h"
#include "tests/unit/render_scene.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

RenderResult render(const Scene& scene, const RenderOptions& o) { return test::render_scene(scene, o); }

RenderOptions options(RenderMode mode, int bounces, int spp = 1, int bounce_rays = 1) {
  RenderOptions o;
  o.mode = mode;
  o.bounces = bounces;
  o.spp = spp;
  o.bounce_rays = bounce_rays;
  return o;
}

// A pure mirror: reflects, and nothing else.
uint32_t add_mirror(Scene& s, double reflect, double spread = 0) {
  Material m;
  m.name = "mirror";
  m.kd = 0;
  m.reflect = reflect;
  m.reflect_spread = spread;
  s.materials.push_back(m);
  return static_cast<uint32_t>(s.materials.size() - 1);
}

TEST(RenderReflections, AMirrorBallUnderASkyShowsTheSkyTimesItsReflectance) {
  constexpr int kRes = 33;
  Scene s = test::empty_scene(kRes, 10, 30);
  s.lights.clear();
  test::add_sphere(s, {0, 0, 0}, 2, add_mirror(s, 0.5));
  s.finalize();
  for (RenderMode mode : {RenderMode::cone, RenderMode::ray}) {
    SCOPED_TRACE(mode == RenderMode::cone ? "cone" : "ray");
    const RenderResult r = render(s, options(mode, 1));
    const float* px = r.film.pixel(kRes / 2, kRes / 2);
    EXPECT_NEAR(px[kR], 0.5 * s.background.x, 1e-6);
    EXPECT_NEAR(px[kG], 0.5 * s.background.y, 1e-6);
    EXPECT_NEAR(px[kB], 0.5 * s.background.z, 1e-6);
    // Without bounces the ball is black (it has no diffuse part).
    const RenderResult none = render(s, options(mode, 0));
    EXPECT_EQ(none.film.pixel(kRes / 2, kRes / 2)[kR], 0.0f);
  }
}

// A lit white ball over a mirror floor, seen from above at an angle: the ball and its
// reflection, whose edges the reflected cones anti-alias as the primary cones do.
Scene ball_over_mirror(double spread) {
  constexpr int kRes = 48;
  Scene s = test::empty_scene(kRes, 10, 40);
  s.camera.from = {0, -8, 6};
  s.camera.at = {0, 0, 0.5};
  s.camera.up = {0, 0, 1};
  s.lights[0].position = {4, -6, 12};
  test::add_sphere(s, {0, 0.5, 1.2}, 1);
  test::add_plane(s, {0, 0, 0}, {0, 0, 1}, add_mirror(s, 0.9, spread));
  s.finalize();
  return s;
}

TEST(RenderReflections, AFlatMirrorMatchesRayModeAtManyRays) {
  const Scene s = ball_over_mirror(0);
  const RenderResult cone = render(s, options(RenderMode::cone, 1));
  const RenderResult rays = render(s, options(RenderMode::ray, 1, 256));
  const RenderResult unreflected = render(s, options(RenderMode::cone, 0));
  const double err = test::mean_rgb_error(cone.film, rays.film);
  const double without = test::mean_rgb_error(unreflected.film, rays.film);
  std::printf("flat mirror, 48x48: cone against ray mode at 256 spp %.5f (no reflections: %.5f)\n", err, without);
  EXPECT_LT(err, 0.006);
  EXPECT_GT(without, 5 * err);
  EXPECT_GT(cone.counters.of(ConeKind::reflection).cones, 0u);
  EXPECT_GT(cone.counters.of(ConeKind::reflection).hits, 0u);
  EXPECT_GT(rays.counters.bounce_rays, 0u);
}

TEST(RenderReflections, ADullMirrorMatchesRayModeOverItsSpread) {
  const Scene s = ball_over_mirror(0.2);
  const RenderResult cone = render(s, options(RenderMode::cone, 1));
  const RenderResult rays = render(s, options(RenderMode::ray, 1, 16, 64));
  const RenderResult sharp = render(ball_over_mirror(0), options(RenderMode::cone, 1));
  const double err = test::mean_rgb_error(cone.film, rays.film);
  const double sharp_err = test::mean_rgb_error(sharp.film, rays.film);
  std::printf(
      "dull mirror (0.2 rad), 48x48: cone against ray mode at 16 spp x 64 bounce rays %.5f (sharp mirror: %.5f)\n",
      err, sharp_err);
  EXPECT_LT(err, 0.01);
  EXPECT_LT(err, sharp_err);
}

// A dull mirror seen head-on under an emitting half-plane whose edge lies half the spread
// off the mirror direction: the centre pixel shows the part of the spread's cap that sees
// the emitter (integrated here over the cap, uniform in solid angle: not the renderer's
// code). The sharp mirror sees none of it; ray mode's one bounce ray per hit is one sample
// of the cap, the pixel's rays covering it together, as shadow rays cover a light.
TEST(RenderReflections, ADullMirrorShowsThePartOfItsSpreadThatSeesAnEmitter) {
  constexpr int kRes = 9;
  constexpr double kSpread = 0.3, kHeight = 5, kEdgeAngle = 0.15;
  Scene s = test::empty_scene(kRes, 10, 5);
  s.lights.clear();
  s.background = {0, 0, 0};
  Material glow;
  glow.name = "glow";
  glow.kd = 0;
  glow.emission = {1, 1, 1};
  s.materials.push_back(glow);
  const uint32_t glowing = static_cast<uint32_t>(s.materials.size() - 1);
  const double edge = kHeight * std::tan(kEdgeAngle);
  test::add_polygon(s, {{edge, -100, kHeight}, {100, -100, kHeight}, {100, 100, kHeight}, {edge, 100, kHeight}},
                    glowing);
  test::add_plane(s, {0, 0, 0}, {0, 0, 1}, add_mirror(s, 1, kSpread));
  s.finalize();
  // The oracle: over the cap of half angle kSpread around +z, the share of solid angle
  // whose direction reaches the emitter (x / z at least tan(kEdgeAngle)).
  constexpr int kRings = 2000, kSectors = 2000;
  double seen = 0, all = 0;
  for (int i = 0; i < kRings; ++i) {
    const double theta = (i + 0.5) / kRings * kSpread;
    for (int j = 0; j < kSectors; ++j) {
      const double phi = (j + 0.5) / kSectors * 2 * M_PI;
      const double w = std::sin(theta);
      all += w;
      if (std::tan(theta) * std::cos(phi) >= std::tan(kEdgeAngle)) seen += w;
    }
  }
  const double expected = seen / all;
  const int c = kRes / 2;
  const double one = render(s, options(RenderMode::ray, 1, 4096, 1)).film.pixel(c, c)[kR];
  const double many = render(s, options(RenderMode::ray, 1, 64, 64)).film.pixel(c, c)[kR];
  const double cone = render(s, options(RenderMode::cone, 1)).film.pixel(c, c)[kR];
  Scene sharp = s;
  sharp.materials.back().reflect_spread = 0;
  const double sharp_px = render(sharp, options(RenderMode::ray, 1, 64, 1)).film.pixel(c, c)[kR];
  std::printf(
      "dull mirror (%.1f rad) under a half-plane emitter: cap share %.4f, ray mode 4096 x 1 %.4f, 64 x 64 "
      "%.4f, cone mode %.4f, sharp mirror %.4f\n",
      kSpread, expected, one, many, cone, sharp_px);
  EXPECT_GT(expected, 0.1);
  EXPECT_NEAR(one, expected, 0.01);
  EXPECT_NEAR(many, expected, 0.01);
  EXPECT_NEAR(cone, expected, 0.03);
  EXPECT_EQ(sharp_px, 0.0);
}

TEST(RenderReflections, FacingMirrorsStopAtTheLimitsAndStayFinite) {
  // The camera between two parallel mirrors, looking along them at a slant: every path
  // bounces until a limit stops it.
  constexpr int kRes = 16;
  for (double reflect : {0.95, 0.5}) {
    Scene s = test::empty_scene(kRes, 10, 30);
    s.camera.from = {0, 0, 0};
    s.camera.at = {1, 0.2, 0.1};
    s.camera.up = {0, 0, 1};
    const uint32_t m = add_mirror(s, reflect);
    test::add_plane(s, {0, -1, 0}, {0, 1, 0}, m);
    test::add_plane(s, {0, 1, 0}, {0, -1, 0}, m);
    s.finalize();
    for (RenderMode mode : {RenderMode::cone, RenderMode::ray}) {
      SCOPED_TRACE(::testing::Message() << reflect << (mode == RenderMode::cone ? " cone" : " ray"));
      RenderOptions o = options(mode, 16);
      const RenderResult r = render(s, o);
      for (int y = 0; y < kRes; ++y)
        for (int x = 0; x < kRes; ++x)
          for (int c : {kR, kG, kB}) ASSERT_TRUE(std::isfinite(r.film.pixel(x, y)[c]));
      // 0.95^16 = 0.44: the depth limit stops these; 0.5^7 < 0.01: the weight does.
      if (reflect > 0.9) {
        EXPECT_GT(r.counters.reflections_at_depth_limit, 0u);
      } else {
        EXPECT_GT(r.counters.reflections_below_contribution, 0u);
        EXPECT_EQ(r.counters.reflections_at_depth_limit, 0u);
      }
    }
  }
}

}  // namespace
}  // namespace ct
