// Materials rendered against closed forms, in cone and ray mode: a checker floor seen
// head-on gives, at each square's centre, the square's colour times kd (N.L) under a point
// light; an emissive sphere with no light gives its emission.
#include <gtest/gtest.h>

#include <cmath>

#include "accel/accel.h"
#include "shading/integrator.h"
#include "tests/unit/render_scene.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

RenderResult render(const Scene& scene, const RenderOptions& o) { return test::render_scene(scene, o); }

RenderOptions options(RenderMode mode, int spp) {
  RenderOptions o;
  o.mode = mode;
  o.spp = spp;
  return o;
}

TEST(RenderMaterials, CheckerFloorHeadOnGivesBothColoursAtSquareCentres) {
  // The camera at (0, 0, 10) sees [-4, 4]^2 of the floor z = 0 on 72 x 72 pixels: squares
  // of size 1 are 9 pixels wide, and a pixel centre lies on every square's centre.
  constexpr int kRes = 72;
  Scene s = test::empty_scene(kRes, 10, 2 * std::atan(0.4) * 180 / M_PI);
  const Vec3 first{0.9, 0.5, 0.1}, second{0.05, 0.2, 0.7};
  Material& m = s.materials[0];
  m.kd = 1;
  m.ks = 0;
  m.checker = CheckerTexture{{first, second}, 1};
  const Vec3 light_pos{0.3, -0.2, 20};
  s.lights[0].position = light_pos;
  s.lights[0].color = {2, 2, 2};
  test::add_plane(s, {0, 0, 0}, {0, 0, 1});
  s.finalize();
  for (const RenderOptions& o : {options(RenderMode::cone, 1), options(RenderMode::ray, 16)}) {
    SCOPED_TRACE(o.mode == RenderMode::cone ? "cone" : "ray");
    const RenderResult r = render(s, o);
    const Camera camera = make_camera(s, o);
    int centres = 0, seen[2] = {0, 0};
    for (int y = 0; y < kRes; ++y)
      for (int x = 0; x < kRes; ++x) {
        // Where the pixel's axis meets the floor.
        const Cone c = camera.primary_cone(x, y);
        const Vec3 p = c.origin + c.dir * (-c.origin.z / c.dir.z);
        const double fx = p.x - std::floor(p.x), fy = p.y - std::floor(p.y);
        if (std::fabs(fx - 0.5) > 1e-9 || std::fabs(fy - 0.5) > 1e-9) continue;
        ++centres;
        const int parity = static_cast<int>(std::floor(p.x) + std::floor(p.y)) & 1;
        ++seen[parity];
        const Vec3 l = light_pos - p;
        const double ndotl = l.z / length(l);
        const Vec3 expected = (parity ? second : first) * (2 * ndotl);
        const float* px = r.film.pixel(x, y);
        // The representative point (cone) or the samples' mean (ray) lie within the square,
        // where N.L changes by less than 2e-5 over a pixel.
        EXPECT_NEAR(px[kR], expected.x, 1e-4) << x << "," << y;
        EXPECT_NEAR(px[kG], expected.y, 1e-4) << x << "," << y;
        EXPECT_NEAR(px[kB], expected.z, 1e-4) << x << "," << y;
        EXPECT_EQ(px[kA], 1.0f);
      }
    EXPECT_EQ(centres, 64);  // 8 x 8 squares
    EXPECT_EQ(seen[0], 32);
    EXPECT_EQ(seen[1], 32);
  }
}

TEST(RenderMaterials, EmissiveSphereWithoutLightsShowsItsEmission) {
  constexpr int kRes = 33;  // odd: the centre pixel's axis passes through the sphere's centre
  Scene s = test::empty_scene(kRes, 10, 30);
  s.lights.clear();
  s.materials[0].emission = {0.25, 0.5, 3};
  test::add_sphere(s, {0, 0, 0}, 2);
  s.finalize();
  for (const RenderOptions& o : {options(RenderMode::cone, 1), options(RenderMode::ray, 16)}) {
    SCOPED_TRACE(o.mode == RenderMode::cone ? "cone" : "ray");
    const RenderResult r = render(s, o);  // kept alive: px points into its film
    const float* px = r.film.pixel(kRes / 2, kRes / 2);
    EXPECT_EQ(px[kR], 0.25f);
    EXPECT_EQ(px[kG], 0.5f);
    EXPECT_EQ(px[kB], 3.0f);
    EXPECT_EQ(px[kA], 1.0f);
  }
}

}  // namespace
}  // namespace ct
