// Refraction rendered: a glass slab seen head-on against Fresnel's closed form at each
// depth limit; glass of index 1 that lets everything through, invisible in both modes; a
// glass ball and a thick slab (scenes/glass.json on a plain board) against ray mode at many
// rays; and extremes (an index of 100, a ball inside a ball, grazing views) with finite
// pixels. The optics of one refracted cone are tested on their own in
// tests/unit/core/geometry/test_cone_optics.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/geometry/cone_optics.h"
#include "shading/integrator.h"
#include "tests/unit/film_compare.h"
#include "tests/unit/render_scene.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

RenderOptions options(RenderMode mode, int bounces, int spp = 1) {
  RenderOptions o;
  o.mode = mode;
  o.bounces = bounces;
  o.spp = spp;
  return o;
}

// Clear glass: transmits (and, by Fresnel, reflects) and nothing else.
uint32_t add_glass(Scene& s, double ior, double transmittance = 1) {
  Material m;
  m.name = "glass";
  m.kd = 0;
  m.transmittance = transmittance;
  m.ior = ior;
  s.materials.push_back(m);
  return static_cast<uint32_t>(s.materials.size() - 1);
}

// An axis-aligned box of six polygons, each wound counterclockwise seen from outside.
void add_box(Scene& s, const Vec3& lo, const Vec3& hi, uint32_t material) {
  const auto v = [&](int i) { return Vec3{i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z}; };
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) test::add_polygon(s, {v(f[0]), v(f[1]), v(f[2]), v(f[3])}, material);
}

TEST(RenderRefractions, ASlabSeenHeadOnMatchesFresnelAtEachDepth) {
  // Looking straight down through a wide slab under a sky of one colour and no light: the
  // centre pixel is the sky times what the followed paths carry. With F the reflectance at
  // normal incidence, bounces 1 keeps the reflection off the top (F), bounces 2 adds the
  // light through both faces ((1 - F)^2); the paths reflected inside need more.
  constexpr int kRes = 9;
  Scene s = test::empty_scene(kRes, 10, 10);
  s.lights.clear();
  add_box(s, {-50, -50, -1}, {50, 50, 1}, add_glass(s, 1.5));
  s.finalize();
  const double f = fresnel_dielectric(1, 1, 1.5);
  ASSERT_NEAR(f, 0.04, 1e-12);
  const double expected[] = {0, f, f + (1 - f) * (1 - f)};
  for (RenderMode mode : {RenderMode::cone, RenderMode::ray}) {
    for (int bounces = 0; bounces <= 2; ++bounces) {
      SCOPED_TRACE(::testing::Message() << name_of(mode) << " bounces " << bounces);
      const RenderResult r = test::render_scene(s, options(mode, bounces));
      EXPECT_NEAR(r.film.pixel(kRes / 2, kRes / 2)[kR], expected[bounces] * s.background.x, 1e-6);
    }
  }
}

// A lit ball on a floor, seen through `glass` (a ball in front of it) or without it.
Scene behind_glass(bool glass, double ior) {
  constexpr int kRes = 40;
  Scene s = test::empty_scene(kRes, 10, 40);
  s.camera.from = {0, -8, 3};
  s.camera.at = {0, 0, 1};
  s.camera.up = {0, 0, 1};
  s.lights[0].position = {4, -6, 12};
  test::add_sphere(s, {0.3, 1.5, 1}, 1);
  test::add_plane(s, {0, 0, 0}, {0, 0, 1});
  if (glass) test::add_sphere(s, {-0.2, -2, 1.3}, 1.1, add_glass(s, ior));
  s.finalize();
  return s;
}

TEST(RenderRefractions, GlassOfIndexOneIsInvisible) {
  // Nothing bends, nothing reflects (Fresnel is 0 between equal indices) and the glass
  // lets all of the light through, also to the shadows behind it.
  for (RenderMode mode : {RenderMode::cone, RenderMode::ray}) {
    SCOPED_TRACE(name_of(mode));
    const RenderResult with = test::render_scene(behind_glass(true, 1), options(mode, 4));
    const RenderResult without = test::render_scene(behind_glass(false, 1), options(mode, 4));
    const double err = test::mean_rgb_error(with.film, without.film);
    double worst = 0;
    for (int y = 0; y < with.film.height(); ++y)
      for (int x = 0; x < with.film.width(); ++x)
        for (int c : {kR, kG, kB})
          worst = std::max(worst, double{std::fabs(with.film.pixel(x, y)[c] - without.film.pixel(x, y)[c])});
    std::printf("glass of index 1 (%s): mean |RGB| difference from the scene without it %.6f, largest %.4f\n",
                name_of(mode), err, worst);
    if (mode == RenderMode::ray) {
      EXPECT_LT(worst, 1e-5);
    } else {
      // A cone carries on from the glass hit's representative point with its footprint:
      // where the glass covers part of a pixel, the beam behind it sees all of the pixel.
      EXPECT_LT(err, 0.002);
    }
    EXPECT_GT(with.counters.of(ConeKind::refraction).cones + with.counters.bounce_rays, 0u);
  }
}

TEST(RenderRefractions, GlassMatchesRayModeAtManyRays) {
  // scenes/glass.json, a glass ball and a thick glass slab, on a plain board (the board's
  // point-sampled checks would alias where ray mode averages them: the level-of-detail
  // issue).
  SceneLoadOptions plain;
  plain.defines = {{"light_squares", "[0.7, 0.7, 0.7]"}, {"dark_squares", "[0.7, 0.7, 0.7]"}};
  const Scene s = load_scene(std::string(CT_SOURCE_DIR) + "/scenes/glass.json", plain);
  RenderOptions cone = options(RenderMode::cone, 6);
  cone.width = cone.height = 64;
  RenderOptions ray = cone;
  ray.mode = RenderMode::ray;
  ray.spp = 256;
  ray.shadow_rays = 4;
  RenderOptions few = ray;
  few.spp = 4;
  RenderOptions opaque = cone;
  opaque.bounces = 0;
  const RenderResult reference = test::render_scene(s, ray);
  const double err = test::mean_rgb_error(test::render_scene(s, cone).film, reference.film);
  const double few_err = test::mean_rgb_error(test::render_scene(s, few).film, reference.film);
  const double opaque_err = test::mean_rgb_error(test::render_scene(s, opaque).film, reference.film);
  std::printf(
      "glass scene 64x64 against ray mode at 256 spp x 4 shadow rays: mean |RGB error| cone %.5f, ray mode at 4 spp "
      "%.5f, cone mode without refraction %.5f\n",
      err, few_err, opaque_err);
  EXPECT_LT(err, 0.004);
  EXPECT_GT(opaque_err, 5 * err);
}

TEST(RenderRefractions, ExtremesStayFinite) {
  // An index of 100 (nearly a mirror, the rest reflected inside), a ball inside a ball, and
  // the camera grazing a slab's face, every path followed to the depth limit: every pixel
  // finite in both modes, and cone mode within its budget of secondary cones.
  for (double ior : {1.0001, 1.5, 100.0}) {
    Scene s = behind_glass(true, ior);
    test::add_sphere(s, {-0.2, -2, 1.3}, 0.5, add_glass(s, 1.3, 0.8));
    add_box(s, {-3, -3, 2.999}, {3, 3, 3.0005}, add_glass(s, ior));
    s.finalize();
    for (RenderMode mode : {RenderMode::cone, RenderMode::ray}) {
      SCOPED_TRACE(::testing::Message() << name_of(mode) << " ior " << ior);
      RenderOptions o = options(mode, 8);
      o.width = o.height = 24;
      o.min_contribution = 0;  // every path to the depth limit, up to the budget of secondary cones
      const RenderResult r = test::render_scene(s, o);
      for (int y = 0; y < r.film.height(); ++y)
        for (int x = 0; x < r.film.width(); ++x)
          for (int c : {kR, kG, kB, kA}) ASSERT_TRUE(std::isfinite(r.film.pixel(x, y)[c]));
      EXPECT_GT(r.counters.refractions_at_depth_limit + r.counters.reflections_at_depth_limit +
                    r.counters.secondary_over_budget,
                0u);
    }
  }
}

}  // namespace
}  // namespace ct
