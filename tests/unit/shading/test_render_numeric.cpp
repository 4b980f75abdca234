// Render tests at the edges of the numeric range the loaders accept (core/scene_io/scene_ranges.h):
// finite input gives finite output in every channel, with every accelerator, and cone and
// ray mode agree; beyond the range, the accelerators refuse with an error, never an abort
// inside Embree.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "accel/accel.h"
#include "core/scene_io/scene_ranges.h"
#include "shading/integrator.h"
#include "tests/unit/render_scene.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

// Twenty ordinary spheres in front of a camera at (0, 0, 10) looking at the origin.
Scene twenty_spheres(int res) {
  Scene s = test::empty_scene(res, 10, 50);
  for (int i = 0; i < 20; ++i)
    test::add_sphere(s, {-3 + (i % 5) * 1.5, -1.5 + (i / 5) * 1.0, -0.5 * (i % 3)}, 0.3 + 0.025 * i);
  return s;
}

RenderResult render_with(const Scene& scene, AccelKind kind, RenderOptions o) {
  return test::render_scene(scene, o, kind);
}

// What an accelerator must not change: RGB, alpha and depth (the counters it may).
std::vector<float> image_channels(const Film& film) {
  std::vector<float> v;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) v.insert(v.end(), film.pixel(x, y), film.pixel(x, y) + kCandidates);
  return v;
}

// The number of non-finite values over every channel of the film.
int non_finite_values(const Film& film) {
  int n = 0;
  for (float v : film.data()) n += !std::isfinite(v);
  return n;
}

constexpr AccelKind kAccels[] = {AccelKind::brute, AccelKind::embree_box, AccelKind::embree_fatray,
                                 AccelKind::automatic};

// A sphere of the given radius around the origin, seen from inside (the camera is 10 from
// its centre); finalizes the scene.
void add_enclosing_sphere(Scene& s, double radius) {
  test::add_sphere(s, {0, 0, 0}, radius);
  s.spheres.back().inside_visible = true;
  s.finalize();
}

// The same res x res image in cone mode and in ray mode (16 rays a pixel).
struct ConeAndRay {
  RenderOptions cone, ray;
};
ConeAndRay cone_and_ray_options(int res) {
  ConeAndRay o;
  o.cone.width = o.cone.height = res;
  o.ray = o.cone;
  o.ray.mode = RenderMode::ray;
  o.ray.spp = 16;
  return o;
}

TEST(RenderNumeric, CameraInsideAHugeSphereIsFiniteAndConeAgreesWithRay) {
  // Up to the largest radius the loaders accept, every pixel sees the sphere's inside (or
  // a small sphere), in cone and ray mode alike: Z finite, no pixel black with alpha 1, no
  // ray that sees only background (beyond the range, all three happen).
  for (double radius : {1e3, 1e9, kMaxCoordinate}) {
    Scene s = twenty_spheres(12);
    add_enclosing_sphere(s, radius);
    auto [cone, ray] = cone_and_ray_options(12);
    const RenderResult ref_cone = render_with(s, AccelKind::brute, cone);
    const RenderResult ref_ray = render_with(s, AccelKind::brute, ray);
    EXPECT_EQ(ref_cone.counters.hitlist_overflows, 0u);
    for (AccelKind kind : kAccels) {
      for (const RenderOptions& o : {cone, ray}) {
        const RenderResult r = render_with(s, kind, o);
        SCOPED_TRACE(std::string(name_of(kind)) + (o.mode == RenderMode::ray ? " ray" : " cone") + " radius " +
                     std::to_string(radius));
        EXPECT_EQ(non_finite_values(r.film), 0);
        const RenderResult& ref = o.mode == RenderMode::ray ? ref_ray : ref_cone;
        EXPECT_EQ(image_channels(r.film), image_channels(ref.film)) << "differs from brute force";
      }
    }
    // Mask compositing leaves up to 1/64 of a cone uncovered at the small spheres' edges
    // (as in front of any background surface); scalar compositing sums exactly.
    cone.composite = CompositeMethod::scalar;
    const RenderResult scalar = render_with(s, AccelKind::brute, cone);
    for (int y = 0; y < 12; ++y)
      for (int x = 0; x < 12; ++x) {
        SCOPED_TRACE("pixel " + std::to_string(x) + "," + std::to_string(y) + " radius " + std::to_string(radius));
        EXPECT_NEAR(scalar.film.pixel(x, y)[kA], 1.0, 1e-6);  // no background shows inside
        EXPECT_NEAR(ref_ray.film.pixel(x, y)[kA], 1.0, 1e-6);
      }
  }
}

TEST(RenderNumeric, InsideAHugeSphereConeAndRayModeSeeTheSame) {
  // The eye near the centre of the sphere, which fills every pixel: cone and ray mode
  // must give the same colour and a finite depth of about the radius.
  for (double radius : {1e3, 1e9, kMaxCoordinate}) {
    Scene s = test::empty_scene(9, 10, 50);
    add_enclosing_sphere(s, radius);
    const auto [cone, ray] = cone_and_ray_options(9);
    const RenderResult c = render_with(s, AccelKind::brute, cone);
    const RenderResult r = render_with(s, AccelKind::brute, ray);
    EXPECT_EQ(non_finite_values(c.film) + non_finite_values(r.film), 0);
    for (int y = 0; y < 9; ++y)
      for (int x = 0; x < 9; ++x) {
        SCOPED_TRACE("pixel " + std::to_string(x) + "," + std::to_string(y) + " radius " + std::to_string(radius));
        const float* cp = c.film.pixel(x, y);
        const float* rp = r.film.pixel(x, y);
        EXPECT_EQ(cp[kA], 1.0f);
        EXPECT_EQ(rp[kA], 1.0f);
        // The cone shades one point, the rays 16 over the pixel: the same surface, nearly
        // the same light.
        for (int ch : {kR, kG, kB}) EXPECT_NEAR(cp[ch], rp[ch], 0.02 * rp[ch] + 1e-3) << "channel " << ch;
        EXPECT_GT(cp[kR], 0.01);  // lit, not black
        // The eye is 10 from the centre; float keeps 6e-8 of the depth.
        EXPECT_NEAR(cp[kDepth], radius, 11 + 1e-6 * radius);
        EXPECT_NEAR(rp[kDepth], radius, 11 + 1e-6 * radius);
      }
  }
}

TEST(RenderNumeric, LargestColoursAndIntensitiesStayFinite) {
  // The loaders cap a background, colour or intensity at kMaxColorValue, where a pixel is
  // still finite in float (at 1e308 the EXR would hold inf).
  Scene s = twenty_spheres(8);
  s.background = {kMaxColorValue, kMaxColorValue, kMaxColorValue};
  s.materials[0].color = {kMaxColorValue, kMaxColorValue, kMaxColorValue};
  s.materials[0].kd = kMaxColorValue;
  s.materials[0].ks = kMaxColorValue;
  for (int i = 0; i < 3; ++i) {
    Light l;
    l.position = {-3.0 + 3 * i, 4, 12};
    l.color = {kMaxColorValue, kMaxColorValue, kMaxColorValue};
    s.lights.push_back(l);
  }
  s.finalize();
  for (RenderMode mode : {RenderMode::cone, RenderMode::ray}) {
    RenderOptions o;
    o.width = o.height = 8;
    o.mode = mode;
    o.spp = 4;
    EXPECT_EQ(non_finite_values(render_with(s, AccelKind::brute, o).film), 0);
  }
}

TEST(RenderNumeric, EmbreeAcceleratorsRefuseAScenePastFloatRangeInsteadOfAborting) {
  // The loaders reject these scenes (scene_ranges); built in code, they reach the guard,
  // which must throw: Embree itself aborts on them (a sphere of radius 1e39 among twenty
  // ordinary ones failed an assertion in its BVH builder; 1e19 failed ray.valid()).
  for (double radius : {1e19, 1e39, 1e300}) {
    Scene s = twenty_spheres(8);
    test::add_sphere(s, {0, 2 * radius, 0}, radius);
    s.finalize();
    for (AccelKind kind : {AccelKind::embree_box, AccelKind::embree_fatray})
      EXPECT_THROW(make_accel(kind, s, CullingHints{s.camera.from, 0.01, false}), std::runtime_error)
          << name_of(kind) << " radius " << radius;
  }
}

TEST(RenderNumeric, FatRaysOfANearly180DegreeViewFallBackToTheConeBVH) {
  // At the edge of the range, the primary cones of a 179.9-degree single-pixel view grow a
  // primitive by thousands of times its distance: past Embree's float range. Fat rays then
  // give way to the cone BVH, and the image is still brute force's.
  Scene s = twenty_spheres(1);
  s.camera.fov_deg = 179.9;
  test::add_sphere(s, {kMaxCoordinate, 0, 0}, 1);
  s.finalize();
  RenderOptions o;
  o.width = o.height = 1;
  const RenderResult ref = render_with(s, AccelKind::brute, o);
  const RenderResult fat = render_with(s, AccelKind::embree_fatray, o);
  EXPECT_EQ(image_channels(fat.film), image_channels(ref.film));
  EXPECT_EQ(non_finite_values(fat.film), 0);
}

}  // namespace
}  // namespace ct
