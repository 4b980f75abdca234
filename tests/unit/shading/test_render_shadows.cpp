// Render tests of shadows: cone mode's footprint-widened shadow cones against ray mode at
// high spp over the same footprint, where a hard shadow edge crosses pixels (each pixel's
// value is its lit fraction) and in a penumbra, and on the paper's figure 2; pixel values
// against closed forms; and ray mode's own error in a penumbra falling with its rays.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "accel/accel.h"
#include "shading/integrator.h"
#include "tests/unit/film_compare.h"
#include "tests/unit/render_scene.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

struct FloorError {
  double mean = 0, max = 0;
  int pixels = 0;
};

// |cone - ray| of the red channel over the pixels the floor alone covers (alpha 1 in both,
// depth that of the floor), relative to the lit floor's value `lit`.
FloorError floor_error(const Scene& scene, RenderOptions cone_opts, int spp, int shadow_rays, double lit) {
  const std::unique_ptr<Accel> accel = make_brute_force_accel(scene);
  cone_opts.mode = RenderMode::cone;
  RenderOptions ray_opts = cone_opts;
  ray_opts.mode = RenderMode::ray;
  ray_opts.spp = spp;
  ray_opts.shadow_method = ShadowMethod::ray;
  ray_opts.shadow_rays = shadow_rays;
  const RenderResult cone = render_pixels({scene, *accel, cone_opts}, nullptr);
  const RenderResult ray = render_pixels({scene, *accel, ray_opts}, nullptr);
  FloorError e;
  for (int y = 0; y < cone.film.height(); ++y)
    for (int x = 0; x < cone.film.width(); ++x) {
      const float* c = cone.film.pixel(x, y);
      const float* r = ray.film.pixel(x, y);
      const double d = std::fabs(c[kR] - r[kR]) / lit;
      e.mean += d;
      e.max = std::max(e.max, d);
      ++e.pixels;
    }
  e.mean /= e.pixels;
  return e;
}

// Looking straight down at a floor; a half-plane occluder above the eye (the camera does
// not see it) casts an edge tilted 10 degrees across the image from a point light far above,
// so that the edge crosses pixels at every fraction.
Scene edge_scene(const Light& light, int res = 24) {
  Scene s = test::empty_scene(res, 10, 30);
  s.background = {0, 0, 0};
  s.lights = {light};
  const double c = std::cos(0.17), sn = std::sin(0.17);
  auto at = [&](double u, double v) { return Vec3{0.137 + u * c - v * sn, u * sn + v * c, 20}; };
  test::add_polygon(s, {at(0, -100), at(100, -100), at(100, 100), at(0, 100)});
  test::add_plane(s, {0, 0, 0}, {0, 0, 1});
  s.finalize();
  return s;
}

TEST(RenderShadows, AHardEdgeAcrossAPixelGivesItsLitFraction) {
  Light point;
  point.position = {0, 0, 1e3};
  const Scene s = edge_scene(point);
  RenderOptions o;
  const double lit = 0.8 * 0.9;  // albedo x kd x N.L (1 to within 1e-5 under a light this far)
  const FloorError cones = floor_error(s, o, 1024, 1, lit);
  o.shadow_method = ShadowMethod::ray;
  const FloorError rays = floor_error(s, o, 1024, 1, lit);
  std::printf("hard edge: shadow cones max %.4f (mean %.5f), one shadow ray per hit max %.4f\n", cones.max,
              cones.mean, rays.max);
  EXPECT_LE(cones.max, 0.05);
  EXPECT_GT(rays.max, 0.3);  // binary per pixel: what the cones' footprint removes
}

TEST(RenderShadows, ABallOnTheFloorShadowsItsContact) {
  // A ball resting on the floor, lit from behind by a sphere light 45 degrees up and seen
  // low from its shadow side, so that the floor around the contact lies in the umbra. The
  // shadow cones from there start a clearance above the floor, where the ball's nearest
  // point lies short of their start; they must still find the ball.
  auto scene = [](bool ball) {
    Scene s = test::empty_scene(32);
    s.camera.from = {0, -5, 0.8};
    s.camera.at = {0, 0, 0.4};
    s.background = {0, 0, 0};
    s.lights[0].type = LightType::sphere;
    s.lights[0].position = {0, 300, 300};
    s.lights[0].radius = 40;
    if (ball) test::add_sphere(s, {0, 0, 1}, 1);
    test::add_plane(s, {0, 0, 0}, {0, 0, 1});
    s.finalize();
    return s;
  };
  const Scene s = scene(true), floor_only = scene(false);
  const std::unique_ptr<Accel> accel = make_brute_force_accel(s);
  const std::unique_ptr<Accel> floor_accel = make_brute_force_accel(floor_only);
  RenderOptions ray_opts;
  ray_opts.mode = RenderMode::ray;
  ray_opts.spp = 64;
  ray_opts.shadow_rays = 16;
  RenderOptions unshadowed;
  unshadowed.shadows = false;
  const RenderResult cone = render_pixels({s, *accel, RenderOptions{}}, nullptr);
  const RenderResult ray = render_pixels({s, *accel, ray_opts}, nullptr);
  const RenderResult lit_ball = render_pixels({s, *accel, unshadowed}, nullptr);
  const RenderResult lit = render_pixels({floor_only, *floor_accel, unshadowed}, nullptr);
  // The pixels that only the floor covers (alike with and without the ball, unshadowed) and
  // that no ray of ray mode finds lit: the umbra.
  int umbra = 0;
  double worst = 0;
  for (int y = 0; y < cone.film.height(); ++y)
    for (int x = 0; x < cone.film.width(); ++x) {
      const float floor_lit = lit.film.pixel(x, y)[kR];
      if (!(lit_ball.film.pixel(x, y)[kR] == floor_lit && ray.film.pixel(x, y)[kR] == 0)) continue;
      ++umbra;
      worst = std::max(worst, double{cone.film.pixel(x, y)[kR] / floor_lit});
    }
  std::printf("ball on the floor: %d umbra pixels, the brightest %.4f of the lit floor in cone mode\n", umbra, worst);
  EXPECT_GT(umbra, 10);
  EXPECT_LE(worst, 0.05);
}

// A spherical light of radius `radius` 1,000 units above the origin, of an irradiance of
// about 1 where a surface faces it.
Light overhead_sphere_light(double radius) {
  Light ball;
  ball.type = LightType::sphere;
  ball.position = {0, 0, 1e3};
  ball.radius = radius;
  ball.color = Vec3{1, 1, 1} / (M_PI * std::pow(radius / 1e3, 2));
  return ball;
}

TEST(RenderShadows, PenumbraOfASphereLightAgainstManyShadowRays) {
  const Light ball = overhead_sphere_light(60);
  const Scene s = edge_scene(ball);
  const double lit = 0.8 * 0.9 * (M_PI * ball.color.x * std::pow(ball.radius / 1e3, 2));
  const FloorError e = floor_error(s, RenderOptions{}, 256, 16, lit);
  std::printf("penumbra: shadow cones against 256 x 16 rays: mean %.5f, max %.4f\n", e.mean, e.max);
  EXPECT_LE(e.mean, 0.01);
  EXPECT_LE(e.max, 0.05);
}

// Ray mode's RMS error in red over the image against `reference`, relative to the lit
// floor's value `lit`.
double ray_mode_error(const Scene& scene, const Accel& accel, const RenderOptions& o, const Film& reference,
                      double lit) {
  const RenderResult r = render_pixels({scene, accel, o}, nullptr);
  double sum = 0;
  for (int y = 0; y < reference.height(); ++y)
    for (int x = 0; x < reference.width(); ++x)
      sum += std::pow((r.film.pixel(x, y)[kR] - reference.pixel(x, y)[kR]) / lit, 2);
  return std::sqrt(sum / (reference.width() * reference.height()));
}

TEST(RenderShadows, RayModeErrorFallsWithSppInAPenumbra) {
  // The baseline every benchmark measures against must gain from every doubling of its rays.
  // A penumbra about five pixels wide, so that both where a ray lands in its pixel and where
  // its shadow ray lands on the light matter: a pairing of the pixel's rays with the light's
  // strata that aliases at some spp raises the error there above the error at half the rays.
  // The former pairing (stratum k m mod n) did at 64 spp x 1 shadow ray: 0.0199 against
  // 0.0169 at 32; a pairing drawn per pixel gives 0.0241, 0.0143, 0.0108, 0.0082 at 16 to
  // 128 spp, and 0.0099, 0.0066, 0.0046, 0.0036 with 4 shadow rays.
  const Scene s = edge_scene(overhead_sphere_light(20), 32);
  const std::unique_ptr<Accel> accel = make_brute_force_accel(s);
  const double lit = 0.8 * 0.9;
  RenderOptions o;
  o.mode = RenderMode::ray;
  o.spp = 2048;
  o.shadow_rays = 8;
  const RenderResult reference = render_pixels({s, *accel, o}, nullptr);
  for (int shadow_rays : {1, 4}) {
    double previous = INFINITY;
    for (int spp : {16, 32, 64, 128}) {
      o.spp = spp;
      o.shadow_rays = shadow_rays;
      const double e = ray_mode_error(s, *accel, o, reference.film, lit);
      std::printf("penumbra, ray mode %d spp x %d shadow rays: RMS error %.5f of the lit floor\n", spp, shadow_rays,
                  e);
      EXPECT_LT(e, previous) << spp << " spp x " << shadow_rays << " shadow rays";
      previous = e;
    }
  }
  // The pairing is drawn from the pixel's coordinates alone: any thread count and tile
  // size give the same bits.
  o.spp = 64;
  o.shadow_rays = 1;
  const auto [one, two] = test::render_on_one_and_two_threads(s, *accel, o);
  EXPECT_TRUE(test::same_bits(one.film, two.film));
}

TEST(RenderShadows, PixelValuesMatchClosedForms) {
  // A floor seen head-on under a directional light at 60 degrees and a sphere light off to
  // the side: albedo kd (E_dir cos 60 + L pi sin^2(a) cos(beta)).
  Scene s = test::empty_scene(9, 10, 30);
  Light sun;
  sun.type = LightType::directional;
  sun.direction = normalize(Vec3{0, -std::sin(M_PI / 3), -std::cos(M_PI / 3)});
  sun.color = {0.7, 0.7, 0.7};
  Light ball;
  ball.type = LightType::sphere;
  ball.position = {300 * std::sin(0.4), 0, 300 * std::cos(0.4)};
  ball.radius = 20;
  ball.color = {10, 10, 10};
  s.lights = {sun, ball};
  test::add_plane(s, {0, 0, 0}, {0, 0, 1});
  s.finalize();
  const std::unique_ptr<Accel> accel = make_brute_force_accel(s);
  const double sin_a = 20.0 / 300;
  const double expected = 0.8 * 0.9 * (0.7 * 0.5 + 10 * M_PI * sin_a * sin_a * std::cos(0.4));
  for (RenderMode mode : {RenderMode::cone, RenderMode::ray}) {
    RenderOptions o;
    o.mode = mode;
    const RenderResult r = render_pixels({s, *accel, o}, nullptr);
    EXPECT_NEAR(r.film.pixel(4, 4)[kR], expected, 1e-5) << name_of(mode);
  }
}

TEST(RenderShadows, Figure2AgainstRayModeAt1024ShadowRays) {
  // One plain colour on both squares: the board's point-sampled checks would alias where
  // ray mode's 64 rays average them, and the difference left is the shadow term.
  SceneLoadOptions plain;
  plain.defines = {{"light_squares", "[0.7, 0.7, 0.7]"}, {"dark_squares", "[0.7, 0.7, 0.7]"}};
  const Scene scene = load_scene(std::string(CT_SOURCE_DIR) + "/scenes/figure2.json", plain);
  const std::unique_ptr<Accel> accel = make_brute_force_accel(scene);
  RenderOptions o;
  o.width = o.height = 128;
  RenderOptions ray = o;
  ray.mode = RenderMode::ray;
  ray.spp = 64;
  ray.shadow_method = ShadowMethod::ray;
  ray.shadow_rays = 16;  // 64 x 16 = 1024 shadow rays over each pixel's footprint and the light
  RenderOptions one_ray = o;
  one_ray.shadow_method = ShadowMethod::ray;
  const RenderResult reference = render_pixels({scene, *accel, ray}, nullptr);
  const double cones = test::mean_rgb_error(render_pixels({scene, *accel, o}, nullptr).film, reference.film);
  const double rays = test::mean_rgb_error(render_pixels({scene, *accel, one_ray}, nullptr).film, reference.film);
  std::printf(
      "figure2 128x128 against ray mode 64 spp x 16 shadow rays: mean |RGB error| shadow cones %.5f, "
      "one shadow ray per hit %.5f\n",
      cones, rays);
  // About twice what shadow cones measure (0.00087); one shadow ray per hit gives 0.0031.
  const double bound = 0.002;
  EXPECT_LE(cones, bound);
  EXPECT_GT(rays, bound);  // a bound that hard shadows from the representative point miss
}

TEST(RenderShadows, ASphereLightIsSeenAsItsEmitter) {
  // The light straight ahead fills the centre pixel: its radiance, in both modes; its own
  // emitter does not shadow the floor it lights.
  Scene s = test::empty_scene(9, 10, 30);
  Light ball;
  ball.type = LightType::sphere;
  ball.position = {0, 0, 0};
  ball.radius = 2;
  ball.color = {5, 4, 3};
  s.lights = {ball};
  test::add_plane(s, {0, 0, -3}, {0, 0, 1});
  s.add_light_emitters();
  s.finalize();
  ASSERT_EQ(s.spheres.size(), 1u);
  EXPECT_EQ(s.lights[0].emitter, 0u);
  const std::unique_ptr<Accel> accel = make_brute_force_accel(s);
  for (RenderMode mode : {RenderMode::cone, RenderMode::ray}) {
    RenderOptions o;
    o.mode = mode;
    const RenderResult r = render_pixels({s, *accel, o}, nullptr);
    EXPECT_NEAR(r.film.pixel(4, 4)[kR], 5, 1e-9) << name_of(mode);
    EXPECT_NEAR(r.film.pixel(4, 4)[kB], 3, 1e-9) << name_of(mode);
    EXPECT_GT(r.film.pixel(0, 0)[kR], 0) << name_of(mode);  // the floor, lit
    if (mode == RenderMode::cone) {
      EXPECT_GT(r.counters.of(ConeKind::shadow).cones, 0u);
      EXPECT_EQ(r.counters.shadow_cones_clear, r.counters.of(ConeKind::shadow).cones);
    }
  }
}

}  // namespace
}  // namespace ct
