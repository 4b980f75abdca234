// Shadow cones and shadow rays against closed forms: a disk occluder between a spherical
// light and a floor. From a floor point the occluder (parallel to the floor) projects to
// an exact circle on the plane one unit above the point, and the light nearly to one (to
// about 1e-3 here, its angular radius being 0.067): the light's visible fraction is one
// minus the area of the two circles' overlap over the light's, the lens formula, which
// knows nothing of our kernels. Umbra and penumbra radii follow from similar triangles.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "accel/accel.h"
#include "shading/cone_tracer.h"
#include "shading/shadow_cones.h"
#include "shading/shadow_rays.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

constexpr double kLightHeight = 300, kLightRadius = 20, kDiskHeight = 10, kDiskRadius = 1;

// Area of the overlap of two circles of radii r1, r2 whose centres lie d apart.
double lens_area(double r1, double r2, double d) {
  if (d >= r1 + r2) return 0;
  if (d <= std::fabs(r1 - r2)) return M_PI * std::min(r1, r2) * std::min(r1, r2);
  const double a1 = std::acos((d * d + r1 * r1 - r2 * r2) / (2 * d * r1));
  const double a2 = std::acos((d * d + r2 * r2 - r1 * r1) / (2 * d * r2));
  const double k = std::sqrt((-d + r1 + r2) * (d + r1 - r2) * (d - r1 + r2) * (d + r1 + r2));
  return r1 * r1 * a1 + r2 * r2 * a2 - 0.5 * k;
}

// The light's visible fraction from floor point (x, 0, 0), by the projected circles.
double expected_visibility(double x) {
  const double light_r = kLightRadius / std::sqrt(kLightHeight * kLightHeight - kLightRadius * kLightRadius);
  const double disk_r = kDiskRadius / kDiskHeight;
  const double d = std::fabs(x / kDiskHeight - x / kLightHeight);
  return 1 - lens_area(light_r, disk_r, d) / (M_PI * light_r * light_r);
}

struct World {
  explicit World(double light_radius = kLightRadius, Vec3 light_at = {0, 0, kLightHeight}) {
    scene = test::empty_scene(8);
    scene.lights.clear();
    Light l;
    l.type = LightType::sphere;
    l.position = light_at;
    l.radius = light_radius;
    l.color = {1, 1, 1};
    scene.lights.push_back(l);
    std::vector<Vec3> disk;
    for (int i = 0; i < 512; ++i) {
      const double t = 2 * M_PI * i / 512;
      // The polygon's area equals the disk's (a circumradius a hair larger).
      const double r = kDiskRadius * std::sqrt(2 * M_PI / (512 * std::sin(2 * M_PI / 512)));
      disk.push_back({r * std::cos(t), r * std::sin(t), kDiskHeight});
    }
    test::add_polygon(scene, disk);
    test::add_plane(scene, {0, 0, 0}, {0, 0, 1});
    build();
  }
  // After a change to the scene.
  void build() {
    scene.finalize();
    accel = make_brute_force_accel(scene);
    tracer = std::make_unique<ConeTracer>(scene, *accel, options);
    setup = std::make_unique<ShadowConeSetup>(scene, *tracer, options);
  }
  // The light's visibility from the floor at (x, y, 0) by a shadow cone starting from a
  // footprint of radius `footprint`, seen from straight above.
  double cone_visibility(double x, double y = 0, double footprint = 1e-7) {
    ConeHit h;
    h.prim = scene.first_plane();
    h.point = {x, y, 0};
    h.normal = {0, 0, 1};
    h.footprint = footprint;
    h.coverage = 1;
    const ShadowCones cones(*setup, h, {0, 0, 1}, scratch, counters);
    const Light& l = scene.lights[0];
    return cones.visibility(l, sample_light(l, h.point));
  }
  double ray_visibility(double x, int rays) {
    const Vec3 p{x, 0, 0};
    const ShadowRays r(*accel, p, scene.first_plane(), true, {0, rays, rays, 0.3}, counters);
    const Light& l = scene.lights[0];
    return r.visibility(l, sample_light(l, p));
  }
  Scene scene;
  RenderOptions options;
  std::unique_ptr<Accel> accel;
  std::unique_ptr<ConeTracer> tracer;
  std::unique_ptr<ShadowConeSetup> setup;
  ShadowScratch scratch;
  RenderCounters counters;
};

TEST(ShadowCones, DiskPenumbraMatchesTheLensArea) {
  World w;
  // Similar triangles: the umbra ends where the occluder's circle stops containing the
  // light's, the penumbra where they stop overlapping.
  const double light_r = kLightRadius / kLightHeight, disk_r = kDiskRadius / kDiskHeight;
  const double slope = 1 / kDiskHeight - 1 / kLightHeight;
  const double umbra = (disk_r - light_r) / slope, penumbra = (disk_r + light_r) / slope;
  EXPECT_NEAR(umbra, 0.345, 1e-3);
  EXPECT_NEAR(penumbra, 1.724, 1e-3);
  double worst = 0;
  for (double x = 0; x <= 2.0; x += 0.05) {
    const double v = w.cone_visibility(x);
    const double e = expected_visibility(x);
    worst = std::max(worst, std::fabs(v - e));
    EXPECT_NEAR(v, e, 0.003) << "x " << x;
    if (x < umbra * 0.97) {
      EXPECT_LT(v, 1e-6) << "in the umbra, x " << x;
    }
    if (x > penumbra * 1.03) {
      EXPECT_EQ(v, 1.0) << "beyond the penumbra, x " << x;
    }
  }
  std::printf("shadow cone against the lens area: worst |error| %.5f\n", worst);
  EXPECT_GT(w.counters.of(ConeKind::shadow).cones, 0u);
}

TEST(ShadowRays, ManyRaysMatchTheLensArea) {
  World w;
  for (double x = 0; x <= 2.0; x += 0.1) EXPECT_NEAR(w.ray_visibility(x, 4096), expected_visibility(x), 0.012);
}

TEST(ShadowCones, ATinyLightGivesTheHardShadow) {
  World w(1e-6);
  // The disk's shadow from a point at 300: radius 300 / 290.
  const double edge = kDiskRadius * kLightHeight / (kLightHeight - kDiskHeight);
  for (double x = 0; x <= 2.0; x += 0.05) {
    if (std::fabs(x - edge) < 0.01) continue;
    EXPECT_EQ(w.cone_visibility(x), x < edge ? 0.0 : 1.0) << "x " << x;
  }
}

TEST(ShadowCones, ExtremesStayFiniteAndInRange) {
  auto in_range = [](double v) { return v >= 0 && v <= 1; };
  {
    World huge(290);  // the light's sphere nearly reaches the disk
    for (double x : {0.0, 0.5, 5.0, 50.0}) EXPECT_TRUE(in_range(huge.cone_visibility(x))) << x;
  }
  {
    World inside(400);  // the floor lies inside the light
    EXPECT_EQ(inside.cone_visibility(0), 1.0);
  }
  {
    World grazing(1, {1e4, 0, 1e-3});  // the light on the floor's horizon
    for (double x : {0.0, 3.0}) EXPECT_TRUE(in_range(grazing.cone_visibility(x)));
  }
  World w;
  // Footprints from a hair to wider than the light's disk at the occluder.
  for (double f : {1e-12, 1e-3, 0.5, 5.0, 1e3}) EXPECT_TRUE(in_range(w.cone_visibility(0.7, 0, f))) << f;
  // An occluder touching the cone's start: a sphere resting on the floor at the point.
  test::add_sphere(w.scene, {0.7, 0, 0.5}, 0.5);
  w.build();
  for (double f : {1e-9, 1e-2, 0.3}) EXPECT_TRUE(in_range(w.cone_visibility(0.7, 0, f))) << f;
}

TEST(ShadowCones, TransparentOccludersAttenuate) {
  World w;
  Material glass;
  glass.name = "glass";
  glass.transmittance = 0.25;
  w.scene.materials.push_back(glass);
  w.scene.polygons[0].material = 1;
  w.build();
  // In the umbra the light is seen only through the glass disk.
  EXPECT_NEAR(w.cone_visibility(0), 0.25, 1e-9);
  EXPECT_EQ(w.cone_visibility(1.9), 1.0);
}

// The light's visibility averaged over a footprint disk of radius f around (x, 0, 0): what
// a pixel's rays would see (midpoint quadrature over the disk).
double footprint_average(double x, double f) {
  const int n = 200;
  double sum = 0, weight = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double u = -f + (i + 0.5) * 2 * f / n, v = -f + (j + 0.5) * 2 * f / n;
      if (u * u + v * v > f * f) continue;
      sum += expected_visibility(std::hypot(x + u, v));
      weight += 1;
    }
  return sum / weight;
}

TEST(ShadowCones, AWideFootprintAveragesThePenumbra) {
  // A footprint a quarter of the light's radius at the occluder: the cone's visibility is
  // nearer the footprint's average than the centre's visibility is.
  World w;
  const double f = 0.15;
  double worst = 0, worst_point = 0;
  for (double x = 0; x <= 2.0; x += 0.05) {
    const double expected = footprint_average(x, f);
    worst = std::max(worst, std::fabs(w.cone_visibility(x, 0, f) - expected));
    worst_point = std::max(worst_point, std::fabs(w.cone_visibility(x) - expected));
  }
  std::printf("footprint %.2f: worst |error| %.4f (the centre's visibility: %.4f)\n", f, worst, worst_point);
  EXPECT_LE(worst, 0.015);
  EXPECT_LT(worst, worst_point);
  EXPECT_GT(w.counters.shadow_cones_matched, 0u);
}

TEST(ShadowCones, OccludersPastTheListSizeStillOcclude) {
  // Twelve strips across the light, each at its own height (no two merge), side by side:
  // from the floor's centre each hides its own part of the light, and all together most of
  // it. A shadow cone keeps shadow_hitlist of them; the ones it drops would let light
  // through.
  auto strips_world = [](int shadow_hitlist) {
    auto w = std::make_unique<World>();
    w->scene.polygons.clear();
    w->scene.vertices.clear();
    for (int i = 0; i < 12; ++i) {
      const double h = kDiskHeight + 0.01 * i, x0 = -0.6 + 0.1 * i, x1 = x0 + 0.1;
      const double s = h / kDiskHeight;  // the same part of the light from the origin at every height
      test::add_polygon(w->scene, {{x0 * s, -s, h}, {x1 * s, -s, h}, {x1 * s, s, h}, {x0 * s, s, h}});
    }
    w->options.shadow_hitlist = shadow_hitlist;
    w->build();
    return w;
  };
  const double rays = strips_world(8)->ray_visibility(0, 4096);
  EXPECT_GT(rays, 0.02);
  EXPECT_LT(rays, 0.2);
  auto eight = strips_world(8);
  auto all = strips_world(16);
  const double cone8 = eight->cone_visibility(0), cone16 = all->cone_visibility(0);
  std::printf("12 strips over the light: rays %.4f, cone with K=8 %.4f, with K=16 %.4f\n", rays, cone8, cone16);
  EXPECT_NEAR(cone16, rays, 0.03);
  EXPECT_GT(cone8, rays + 0.1);  // four strips dropped
}

}  // namespace
}  // namespace ct
