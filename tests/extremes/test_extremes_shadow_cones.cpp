// Shadow cones at the extremes: lights that subtend 1e-9 .. 1.4 rad, worlds scaled from
// 1e-4 to 1e7, lights 1e-7 rad above the surface's horizon. The world is the one of
// tests/unit/shading/test_shadow_cones.cpp (a disk occluder between a spherical light and a
// floor) scaled by s: the light's visibility is then a function of x / s alone, and must be
// finite, in [0, 1], the same at every scale, and continuous as the occluder slides across
// the light wherever the cone is wider than a ray (a ray-thin one steps: so does its
// geometry's shadow).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "accel/accel.h"
#include "shading/cone_tracer.h"
#include "shading/shadow_cones.h"
#include "tests/unit/core/coverage/coverage_oracle.h"
#include "tests/unit/core/coverage/test_coverage_configs.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

constexpr double kLightHeight = 300, kDiskHeight = 10, kDiskRadius = 1;

const double kScales[] = {1e-4, 1e-2, 1, 1e3, 1e7};
const double kLightSpreads[] = {1e-9, 1e-7, 1e-5, 1e-3, 0.03, 0.3, 0.8, 1.4};

// A floor (z = 0), a disk occluder of radius s at height 10 s centred over x = disk_x s,
// and a spherical light subtending `spread` at `light_at` (times s).
struct ScaledWorld {
  ScaledWorld(double s, double spread, Vec3 light_at = {0, 0, kLightHeight}, double disk_x = 0) : s(s) {
    scene = test::empty_scene(8);
    scene.lights.clear();
    Light l;
    l.type = LightType::sphere;
    l.position = light_at * s;
    l.radius = length(l.position) * std::sin(spread);
    l.color = {1, 1, 1};
    scene.lights.push_back(l);
    std::vector<Vec3> disk;
    for (int i = 0; i < 128; ++i) {
      const double t = 2 * M_PI * i / 128;
      disk.push_back(Vec3{disk_x + kDiskRadius * std::cos(t), kDiskRadius * std::sin(t), kDiskHeight} * s);
    }
    test::add_polygon(scene, disk);
    test::add_plane(scene, {0, 0, 0}, {0, 0, 1});
    scene.finalize();
    accel = make_brute_force_accel(scene);
    tracer = std::make_unique<ConeTracer>(scene, *accel, options);
    setup = std::make_unique<ShadowConeSetup>(scene, *tracer, options);
  }
  // The light's visibility from floor point (x s, 0, 0), seen from straight above through
  // a footprint of radius `footprint` s.
  double visibility(double x, double footprint = 1e-7) {
    ConeHit h;
    h.prim = scene.first_plane();
    h.point = {x * s, 0, 0};
    h.normal = {0, 0, 1};
    h.footprint = footprint * s;
    h.coverage = 1;
    const ShadowCones cones(*setup, h, {0, 0, 1}, scratch, counters);
    const Light& l = scene.lights[0];
    return cones.visibility(l, sample_light(l, h.point));
  }
  double s;
  Scene scene;
  RenderOptions options;
  std::unique_ptr<Accel> accel;
  std::unique_ptr<ConeTracer> tracer;
  std::unique_ptr<ShadowConeSetup> setup;
  ShadowScratch scratch;
  RenderCounters counters;
};

bool in_range(double v) { return std::isfinite(v) && v >= 0 && v <= 1; }

TEST(ShadowCones, ShadowConeIsFiniteAtEverySpreadAndDistance) {
  // shadow_cone() itself: a light subtending a at distance d (a directional one as a point
  // `far` away), footprints from a hair to wider than the light.
  for (double a : kLightSpreads)
    for (double d : {1e-4, 1e-2, 1.0, 1e3, 1e7})
      for (double f : {0.0, 1e-9, 1e-3, 0.5, 2.0}) {
        ShadowStart start;
        start.point = {0.5 * d, -0.25 * d, 0};
        start.normal = {0, 0, 1};
        start.view = normalize(Vec3{0.2, 0, 1});
        start.footprint = f * d;
        LightSample ls;
        ls.dir = normalize(Vec3{0.1, 0.3, 1});
        ls.distance = d;
        ls.sin_a = std::sin(a);
        ShadowCone c;
        const ShadowShape shape = shadow_cone(start, ls, d * ls.sin_a, 1e3 * d, &c);
        EXPECT_TRUE(std::isfinite(c.footprint_radius) && c.footprint_radius >= 0) << a << " " << d << " " << f;
        EXPECT_TRUE(std::isfinite(c.light_disk) && c.light_disk >= 0) << a << " " << d << " " << f;
        if (shape != ShadowShape::cone) continue;
        const ConeFrame& fr = c.frame;
        EXPECT_TRUE(fr.half_angle >= 0 && fr.half_angle < M_PI / 2) << a << " " << d << " " << f;
        EXPECT_TRUE(std::isfinite(fr.apex.x) && std::isfinite(fr.apex.y) && std::isfinite(fr.apex.z));
        EXPECT_TRUE(std::isfinite(fr.z_near) && std::isfinite(fr.z_far) && fr.z_far > fr.z_near)
            << a << " " << d << " " << f;
        EXPECT_TRUE(std::isfinite(c.start_depth) && c.start_depth >= 0) << a << " " << d << " " << f;
      }
}

TEST(ShadowCones, VisibilityIsTheSameAtEveryScale) {
  // A world scaled by 1e-4 .. 1e7 casts the same shadow in units of its scale: the
  // visibility at each x / s matches the unit world's to 1e-12 (measured: 4.4e-16), and lies in [0, 1].
  for (double spread : {1e-3, 0.03, 0.3}) {
    ScaledWorld unit(1, spread);
    double worst = 0;
    for (double s : kScales) {
      ScaledWorld w(s, spread);
      for (double x = 0; x <= 3.0; x += 0.0625) {
        const double v = w.visibility(x), ref = unit.visibility(x);
        ASSERT_TRUE(in_range(v)) << "s " << s << " x " << x << " " << v;
        worst = std::max(worst, std::fabs(v - ref));
      }
    }
    std::printf("light spread %g: worst |visibility(s) - visibility(1)| over s in 1e-4 .. 1e7: %.3e\n", spread,
                worst);
    EXPECT_LE(worst, 1e-12) << spread;
  }
}

TEST(ShadowCones, VisibilityIsContinuousAsTheOccluderSlidesAcross) {
  // The disk's edge slides across the shadow cone of a fixed floor point. At the disk's
  // height the cone's cross-section has radius rho ~ 10 tan(spread) (plus the footprint's
  // share), so the visibility goes from 0 to 1 as the offset goes from 1 - rho to 1 + rho,
  // at most 2 / (pi rho) per unit of offset (a straight edge across a disk). In steps of
  // rho / 100 that is 0.0064; a jump (a primitive dropped or counted twice) is far more.
  // Up to spread 0.8: at 1.4 the light's sphere reaches below the disk.
  double worst_step = 0;
  for (double s : kScales)
    for (double spread : {1e-7, 1e-5, 1e-3, 0.03, 0.3, 0.8}) {
      const double rho = kDiskHeight * std::tan(spread);
      const int steps = 400;
      double prev = -1, biggest_step = 0, lo = 1, hi = 0;
      for (int i = 0; i <= steps; ++i) {
        const double offset = kDiskRadius - 2 * rho + 4 * rho * i / steps;
        ScaledWorld w(s, spread, {0, 0, kLightHeight}, offset);
        const double v = w.visibility(0);
        ASSERT_TRUE(in_range(v)) << "s " << s << " spread " << spread << " offset " << offset << " " << v;
        if (prev >= 0) biggest_step = std::max(biggest_step, std::fabs(v - prev));
        prev = v;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      // Fully lit with the disk aside; with it over the point, hidden but for what of the
      // cross-section lies outside the disk (1 - 1 / rho^2 of it when rho > 1).
      EXPECT_EQ(hi, 1.0) << "s " << s << " spread " << spread;
      EXPECT_LE(lo, rho > 1 ? 1 - 0.5 / (rho * rho) : 0.01) << "s " << s << " spread " << spread;
      EXPECT_LE(biggest_step, 0.02) << "s " << s << " spread " << spread;
      worst_step = std::max(worst_step, biggest_step);
    }
  std::printf("an occluder sliding across in steps of 1/400 of its penumbra: largest change %.4f\n", worst_step);
}

TEST(ShadowCones, VisibilityAgainstTheOracleOverSpreadAndScale) {
  // From a point (footprint 0), the light's visibility is one minus the fraction of the
  // light's cone (apex the point, half angle its spread) that the disk polygon covers:
  // what the long-double coverage oracle integrates. Over the disk's offsets across the
  // penumbra (as above), the shadow cone's worst |error| per spread and scale is printed as
  // "extremes-shadow SPREAD SCALE ERROR" lines for tools/bench/extremes.py. Measured:
  // 1e-16 .. 3e-16 from spread 1e-7 on, 6.7e-12 at 1e-9 (the unit world's oracle for every scale);
  // bounded at 1e-14 + 3e-20 / spread.
  double worst_all = 0;
  for (double spread : {1e-9, 1e-7, 1e-5, 1e-3, 0.03, 0.3, 0.8}) {
    const double rho = kDiskHeight * std::tan(spread);
    const ConeFrame light_cone = testcfg::make_cone(spread, {0, 0, 0}, {0, 0, 1});
    auto offset = [&](int i) { return kDiskRadius - 2 * rho + 4 * rho * i / 16; };
    // The oracle in the unit world's coordinates, once per offset for every scale.
    std::vector<double> ref;
    for (int i = 0; i <= 16; ++i) {
      const ScaledWorld unit(1, spread, {0, 0, kLightHeight}, offset(i));
      ref.push_back(1 - static_cast<double>(oracle::polygon(light_cone, unit.scene.vertices.data(), 128).fraction));
    }
    for (double s : kScales) {
      double worst = 0;
      for (int i = 0; i <= 16; ++i) {
        ScaledWorld w(s, spread, {0, 0, kLightHeight}, offset(i));
        worst = std::max(worst, std::fabs(w.visibility(0, 0) - ref[i]));
      }
      std::printf("extremes-shadow %.3g %.3g %.6e\n", spread, s, worst);
      EXPECT_LE(worst, 1e-14 + 3e-20 / spread) << "spread " << spread << " s " << s;
      worst_all = std::max(worst_all, worst * spread);
    }
  }
  std::printf("shadow cones against the oracle: worst |error| x spread %.2e\n", worst_all);
}

TEST(ShadowCones, GrazingLightsStayInRangeAndContinuous) {
  // A light at elevation e above the floor's horizon, e from 1e-7 to 0.3 rad, 1e4 s away,
  // subtending 1e-9 or 1e-3: the visibility (no occluder between) stays in [0, 1] and
  // changes smoothly with e.
  for (double s : kScales)
    for (double spread : {1e-9, 1e-3}) {
      double prev = -1, biggest_step = 0;
      for (double e = 1e-7; e <= 0.3; e *= 1.2) {
        ScaledWorld w(s, spread, Vec3{std::cos(e), 0, std::sin(e)} * 1e4);
        for (double x : {-3.0, 0.0, 3.0}) {
          const double v = w.visibility(x, 1e-3);
          ASSERT_TRUE(in_range(v)) << "s " << s << " e " << e << " x " << x << " " << v;
        }
        const double v = w.visibility(-3.0, 1e-3);
        if (prev >= 0) biggest_step = std::max(biggest_step, std::fabs(v - prev));
        prev = v;
      }
      EXPECT_LE(biggest_step, 0.2) << "s " << s << " spread " << spread;
    }
}

}  // namespace
}  // namespace ct
