// Huge and tiny primitives side by side in one scene: a ground sphere of radius 1e6 and a
// backdrop sphere of radius 1e7 beside spheres of radius 1e-3 and 1e-5 and triangles 1e-3
// across, seen from 0.05 away, shadowed by a point and a spherical light; also translated
// 1e3 from the origin (where a float keeps 6e-5 of the position: a twentieth of the small
// spheres' radius). Every accelerator must render brute force's image, in cone mode (per
// pixel and through Warnock) and in ray mode; every pixel finite and in range.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "shading/integrator.h"
#include "tests/unit/render_scene.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

constexpr int kRes = 24;

// Without `small`, only the two huge spheres (to see where the small things show).
Scene mixed_scales(const Vec3& offset, bool small = true) {
  Scene s = test::empty_scene(kRes, 0.05, 40);
  s.camera.from = s.camera.from + offset;
  s.camera.at = s.camera.at + offset;
  s.lights[0].position = Vec3{0.03, 0.04, 0.12} + offset;
  Light l;
  l.type = LightType::sphere;
  l.position = Vec3{-0.05, 0.1, 0.08} + offset;
  l.radius = 0.005;
  l.visible = false;
  s.lights.push_back(l);
  // The ground 0.004 below the small things, the backdrop 0.02 behind them.
  test::add_sphere(s, Vec3{0, -1e6 - 0.004, 0} + offset, 1e6);
  test::add_sphere(s, Vec3{0, 0, -1e7 - 0.02} + offset, 1e7);
  for (int i = 0; i < 16 && small; ++i) {
    const Vec3 c = Vec3{-0.012 + 0.008 * (i % 4), -0.003 + 0.004 * (i / 4), -0.001 * (i % 3)} + offset;
    test::add_sphere(s, c, i % 5 == 0 ? 1e-5 : 1e-3);
  }
  for (int i = 0; i < 8 && small; ++i) {
    const Vec3 c = Vec3{-0.01 + 0.003 * i, 0.011, 0.0005 * (i % 2)} + offset;
    test::add_polygon(s, {c, c + Vec3{1e-3, 0, 0}, c + Vec3{0.3e-3, 0.9e-3, 0.2e-3}});
  }
  s.finalize();
  return s;
}

// RGB, alpha and depth of every pixel (the counters an accelerator may change).
std::vector<float> image_channels(const Film& film) {
  std::vector<float> v;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) v.insert(v.end(), film.pixel(x, y), film.pixel(x, y) + kCandidates);
  return v;
}

RenderResult render(const Scene& scene, const RenderOptions& o, AccelKind kind) {
  if (o.driver != Driver::warnock) return test::render_scene(scene, o, kind);
  const Camera camera = make_camera(scene, o);
  const std::unique_ptr<Accel> accel = make_accel(kind, scene, {camera.eye(), camera.tan_spread(), false});
  return render_warnock({scene, *accel, o}, nullptr);
}

TEST(MixedScales, EveryAcceleratorRendersBruteForcesImage) {
  RenderOptions cone;
  cone.width = cone.height = kRes;
  RenderOptions warnock = cone;
  warnock.driver = Driver::warnock;
  RenderOptions ray = cone;
  ray.mode = RenderMode::ray;
  ray.spp = 4;
  for (const Vec3& offset : {Vec3{0, 0, 0}, Vec3{1e3, -1e3, 1e3}}) {
    const Scene s = mixed_scales(offset);
    for (const RenderOptions& o : {cone, warnock, ray}) {
      const std::string what = std::string(o.mode == RenderMode::ray     ? "ray"
                                           : o.driver == Driver::warnock ? "warnock"
                                                                         : "cone") +
                               " offset " + std::to_string(offset.x);
      const RenderResult ref = render(s, o, AccelKind::brute);
      // The scene is what it claims: the small things change many pixels of the huge
      // spheres' image, and no pixel sees background (the backdrop fills the view). Mask
      // compositing leaves up to 1/64 of a cone uncovered at each small thing's edge (as in
      // tests/unit/shading/test_render_numeric.cpp: measured down to alpha 0.974 here), so
      // cone mode is checked composited as scalars.
      RenderOptions scalar = o;
      scalar.composite = CompositeMethod::scalar;
      const RenderResult summed = render(s, o.mode == RenderMode::cone ? scalar : o, AccelKind::brute);
      const RenderResult big = render(mixed_scales(offset, false), o, AccelKind::brute);
      int small = 0, bad = 0, background = 0;
      float min_alpha = 1;
      for (int y = 0; y < kRes; ++y)
        for (int x = 0; x < kRes; ++x) {
          const float* p = ref.film.pixel(x, y);
          for (int c : {kR, kG, kB}) bad += !(std::isfinite(p[c]) && p[c] >= 0);
          bad += !(p[kA] >= 0 && p[kA] <= 1) + !(std::isfinite(p[kDepth]) && p[kDepth] >= 0);
          background += summed.film.pixel(x, y)[kA] < 1 - 1e-6f;
          min_alpha = std::min(min_alpha, p[kA]);
          small += std::fabs(p[kDepth] - big.film.pixel(x, y)[kDepth]) > 1e-4f;
        }
      std::printf("%s: the small things show in %d of %d pixels, alpha >= %.4f\n", what.c_str(), small, kRes * kRes,
                  min_alpha);
      EXPECT_EQ(bad, 0) << what;
      EXPECT_EQ(background, 0) << what;
      EXPECT_GT(small, 20) << what;
      for (AccelKind kind : {AccelKind::embree_box, AccelKind::embree_fatray, AccelKind::automatic})
        EXPECT_EQ(image_channels(render(s, o, kind).film), image_channels(ref.film))
            << name_of(kind) << " differs from brute force, " << what;
    }
  }
}

}  // namespace
}  // namespace ct
