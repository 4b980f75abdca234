// Render tests of ambient light (shading/ambient.h): the cone layout's weights, a plane
// that nothing occludes (exact), a floor-wall corner against the closed form of the sky's
// cosine-weighted fraction the wall hides, and a sphere over a floor, cone mode's broad
// cones against ray mode's many cosine-weighted rays over the same hemisphere.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "accel/accel.h"
#include "shading/ambient_cones.h"
#include "shading/integrator.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

constexpr Vec3 kSky{0.5, 0.4, 0.3};

// The scene's lights go: what the images hold is ambient light alone.
Scene ambient_scene(int res, double dist = 10.0, double fov_deg = 30.0) {
  Scene s = test::empty_scene(res, dist, fov_deg);
  s.lights.clear();
  s.background = {0, 0, 0};
  s.ambient = kSky;
  return s;
}

RenderResult render_ambient(const Scene& s, RenderMode mode, AmbientMethod method, double distance = 0, int spp = 1,
                            int rays = 16) {
  const std::unique_ptr<Accel> accel = make_brute_force_accel(s);
  RenderOptions o;
  o.mode = mode;
  o.shadow_method = mode == RenderMode::ray ? ShadowMethod::ray : ShadowMethod::cone;
  o.ambient = method;
  o.ambient_distance = distance;
  o.spp = spp;
  o.ambient_rays = rays;
  return render_pixels({s, *accel, o}, nullptr);
}

TEST(RenderAmbient, TheConesWeighTheHemisphereAndStayAboveItsHorizon) {
  for (int n : {2, 4, 6, 8, 16, 64}) {
    const std::vector<AmbientCone> layout = ambient_cone_layout(n);
    ASSERT_EQ(static_cast<int>(layout.size()), n);
    double weight = 0;
    for (const AmbientCone& c : layout) {
      weight += c.weight;
      EXPECT_NEAR(length(c.axis), 1.0, 1e-12);
      // The rim's lowest point: the axis's polar angle plus the half angle.
      EXPECT_LE(std::acos(c.axis.z) + std::atan(c.tan_a), 0.5 * M_PI + 1e-9) << n;
    }
    EXPECT_NEAR(weight, 1.0, 1e-12) << n;
  }
}

TEST(RenderAmbient, APlaneAloneReflectsAlbedoTimesKdTimesTheSky) {
  Scene s = ambient_scene(8);
  test::add_plane(s, {0, 0, 0}, {0, 0, 1});
  s.finalize();
  const Vec3 expected = kSky * (0.8 * 0.9);
  for (RenderMode mode : {RenderMode::cone, RenderMode::ray})
    for (AmbientMethod method : {AmbientMethod::constant, AmbientMethod::cones}) {
      const RenderResult r = render_ambient(s, mode, method);
      for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
          const float* p = r.film.pixel(x, y);
          EXPECT_FLOAT_EQ(p[kR], expected.x) << name_of(mode) << " " << name_of(method);
          EXPECT_FLOAT_EQ(p[kB], expected.z) << name_of(mode) << " " << name_of(method);
        }
      EXPECT_EQ(r.counters.of(ConeKind::ambient).cones,
                mode == RenderMode::cone && method == AmbientMethod::cones ? 64u * 6u : 0u);
    }
  // Off, or a black sky: nothing traced, nothing added.
  Scene black = s;
  black.ambient = {0, 0, 0};
  const RenderResult none = render_ambient(black, RenderMode::cone, AmbientMethod::cones);
  EXPECT_EQ(none.counters.of(ConeKind::ambient).cones, 0u);
  EXPECT_EQ(none.film.pixel(3, 3)[kR], 0.0f);
  EXPECT_EQ(render_ambient(s, RenderMode::cone, AmbientMethod::off).film.pixel(3, 3)[kR], 0.0f);
}

// The cosine-weighted fraction of the sky hidden from a floor point at distance h from an
// infinite wall, counting the wall only within distance D: cosine-weighted directions
// project to the unit disk uniformly, and a direction of horizontal component d_x toward
// the wall reaches it at h / d_x, so the hidden part is the disk's segment beyond s = h / D.
double corner_hidden_fraction(double h, double distance) {
  const double s = std::min(1.0, h / distance);
  return (std::acos(s) - s * std::sqrt(1 - s * s)) / M_PI;
}

TEST(RenderAmbient, ALightsEmitterIsSky) {
  // A sphere light close over the floor, well inside the ambient distance: its emitter
  // hides no sky, so that its light is not counted twice.
  Scene s = ambient_scene(8);
  Light ball;
  ball.type = LightType::sphere;
  ball.position = {0, 0, 2};
  ball.radius = 1;
  ball.color = {3, 3, 3};
  s.lights = {ball};
  test::add_plane(s, {0, 0, 0}, {0, 0, 1});
  s.add_light_emitters();
  s.finalize();
  for (RenderMode mode : {RenderMode::cone, RenderMode::ray}) {
    const RenderResult constant = render_ambient(s, mode, AmbientMethod::constant, 100);
    const RenderResult cones = render_ambient(s, mode, AmbientMethod::cones, 100);
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x)
        EXPECT_FLOAT_EQ(cones.film.pixel(x, y)[kR], constant.film.pixel(x, y)[kR]) << name_of(mode);
  }
}

TEST(RenderAmbient, AFloorWallCornerAgainstItsClosedForm) {
  // Looking down at the floor point at distance 1 from the wall x = -1 (a black wall:
  // it hides the sky and sends nothing back).
  Scene s = ambient_scene(9, 10, 10);
  Material wall;
  wall.name = "black";
  wall.kd = 0;
  s.materials.push_back(wall);
  test::add_plane(s, {0, 0, 0}, {0, 0, 1});
  test::add_plane(s, {-1, 0, 0}, {1, 0, 0}, 1);
  s.finalize();
  const double lit = kSky.x * 0.8 * 0.9;
  for (double distance : {1e6, 2.0, 1.25}) {
    const double hidden = corner_hidden_fraction(1.0, distance);
    const double cones = 1 -
                         render_ambient(s, RenderMode::cone, AmbientMethod::cones, distance).film.pixel(4, 4)[kR] /
                             lit;
    const double rays = 1 - render_ambient(s, RenderMode::ray, AmbientMethod::cones, distance, 1, 4096)
                                    .film.pixel(4, 4)[kR] /
                                lit;
    std::printf("corner, distance %g: hidden %.4f, 6 cones %.4f, 4096 rays %.4f\n", distance, hidden, cones, rays);
    EXPECT_NEAR(rays, hidden, 0.005) << distance;
    EXPECT_NEAR(cones, hidden, 0.06) << distance;
  }
  // A white wall sends back half its kd x albedo x the sky over the part it hides.
  s.materials[1] = s.materials[0];
  const double back = 0.5 * 0.9 * 0.8;
  const double expected = lit * (1 - 0.5 + 0.5 * back);
  EXPECT_NEAR(render_ambient(s, RenderMode::ray, AmbientMethod::cones, 1e6, 1, 4096).film.pixel(4, 4)[kR], expected,
              0.005 * lit);
  EXPECT_NEAR(render_ambient(s, RenderMode::cone, AmbientMethod::cones, 1e6).film.pixel(4, 4)[kR], expected,
              0.06 * lit);
}

TEST(RenderAmbient, ASphereOverAFloorAgainstManyAmbientRays) {
  // A sphere of radius 1.5 hovering 0.2 above the floor, seen from above and to the side.
  Scene s = ambient_scene(32, 10, 40);
  s.camera.from = {0, -9, 7};
  test::add_plane(s, {0, 0, 0}, {0, 0, 1});
  test::add_sphere(s, {0, 0, 1.7}, 1.5);
  s.finalize();
  const double lit = kSky.x * 0.8 * 0.9;
  for (int n : {4, 6, 8}) {
    const std::unique_ptr<Accel> accel = make_brute_force_accel(s);
    RenderOptions o;
    o.ambient = AmbientMethod::cones;
    o.ambient_distance = 6;
    o.ambient_cones = n;
    const RenderResult cone = render_pixels({s, *accel, o}, nullptr);
    static const RenderResult ray = render_ambient(s, RenderMode::ray, AmbientMethod::cones, 6, 16, 64);
    double mean = 0, max = 0;
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 32; ++x) {
        const double d = std::fabs(cone.film.pixel(x, y)[kR] - ray.film.pixel(x, y)[kR]) / lit;
        mean += d;
        max = std::max(max, d);
      }
    mean /= 32 * 32;
    std::printf("sphere over a floor, %d ambient cones against 16 spp x 64 ambient rays: mean %.4f, max %.4f\n", n,
                mean, max);
    EXPECT_LE(mean, 0.03) << n;
  }
}

}  // namespace
}  // namespace ct
