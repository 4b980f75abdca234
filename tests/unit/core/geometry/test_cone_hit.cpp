// cone_may_touch (the quick in/out test, with the edge-plane test for convex polygons and
// the far-end test for cones of finite depth) is conservative: it never rejects a
// primitive the cone covers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/geometry/cone_hit.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

TEST(ConeMayTouch, NeverRejectsACoveredPrimitive) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(-1, 1), u01(0, 1);
  std::normal_distribution<double> g;
  int covered = 0, rejected_wrongly = 0, rejected = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Scene s = test::empty_scene(8);
    for (int i = 0; i < 50; ++i) {
      const Vec3 c{3 * u(rng), 3 * u(rng), 3 * u(rng)};
      const double size = std::exp(-5 + 5.5 * u01(rng));
      if (i % 5 == 0) {
        test::add_polygon(s,
                          {c, c + Vec3{size, 0, 0}, c + Vec3{size, size, 0.3 * size}, c + Vec3{0, size, 0.3 * size}});
      } else {
        test::add_polygon(s, {c, c + Vec3{size * u(rng), size * u(rng), size * u(rng)},
                              c + Vec3{size * u(rng), size * u(rng), size * u(rng)}});
      }
    }
    s.finalize();
    for (int k = 0; k < 400; ++k) {
      const double spread = std::exp(std::log(1e-9) + (std::log(1.4) - std::log(1e-9)) * u01(rng));
      Cone cone;
      cone.origin = {6 * u(rng), 6 * u(rng), 6 * u(rng)};
      const uint32_t target = static_cast<uint32_t>(rng() % s.prim_count());
      const Polygon& tp = s.polygons[target];
      const double jitter = std::tan(spread) * length(tp.bound_center - cone.origin) * 2 + tp.bound_radius * 0.5;
      cone.dir = normalize(tp.bound_center + Vec3{g(rng), g(rng), g(rng)} * jitter - cone.origin);
      cone.tan_spread = std::tan(spread);
      const ConeFrame f = ConeFrame::from(cone);
      for (uint32_t p = 0; p < s.prim_count(); ++p) {
        const bool may = cone_may_touch(s, f, p);
        rejected += !may;
        ConeHit h;
        ConeCounters cc;
        if (!cone_coverage(s, f, p, CoverageMethod::exact, &h, cc)) continue;
        ++covered;
        if (!may) {
          ++rejected_wrongly;
          ADD_FAILURE() << "rejected a covered polygon: coverage " << h.coverage << " spread " << spread;
        }
      }
    }
  }
  std::printf("cone_may_touch: %d covered primitives, %d rejected in all, %d wrongly\n", covered, rejected,
              rejected_wrongly);
  EXPECT_GT(covered, 5000);
  EXPECT_EQ(rejected_wrongly, 0);
}

TEST(ConeMayTouch, NeverRejectsACoveredPolygonOfTheSpdMeshes) {
  // Quads and triangles as NFF prints them (6 digits: planar only to ~1e-6).
  std::mt19937_64 rng(43);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u01(0, 1);
  int covered = 0, wrong = 0;
  for (const char* name : {"teapot", "mount", "tetra", "gears"}) {
    const Scene s = load_scene(std::string(CT_SHARED_DIR) + "/spd/" + name + ".nff");
    for (int k = 0; k < 3000; ++k) {
      const uint32_t target = static_cast<uint32_t>(s.spheres.size() + rng() % s.polygons.size());
      const Polygon& tp = s.polygons[s.local_index(target)];
      const double spread = std::exp(std::log(1e-7) + (std::log(0.5) - std::log(1e-7)) * u01(rng));
      Cone cone;
      cone.origin = s.camera.from + Vec3{g(rng), g(rng), g(rng)} * 0.5;
      const double jitter = std::tan(spread) * length(tp.bound_center - cone.origin) * 2 + tp.bound_radius;
      cone.dir = normalize(tp.bound_center + Vec3{g(rng), g(rng), g(rng)} * jitter - cone.origin);
      cone.tan_spread = std::tan(spread);
      const ConeFrame f = ConeFrame::from(cone);
      // The target and its neighbours in the file (they share its edges).
      for (uint32_t p = std::max<uint32_t>(target, 40) - 40; p < std::min(s.prim_count(), target + 40); ++p) {
        ConeHit h;
        ConeCounters cc;
        if (!cone_coverage(s, f, p, CoverageMethod::exact, &h, cc)) continue;
        ++covered;
        if (!cone_may_touch(s, f, p)) {
          ++wrong;
          ADD_FAILURE() << name << ": rejected polygon " << p << " with coverage " << h.coverage;
        }
      }
    }
  }
  EXPECT_GT(covered, 10000);
  EXPECT_EQ(wrong, 0);
}

// Cones that end where polygons are, as shadow cones do (from a point light to just short
// of a facet): the far-end test rejects the polygons whose covered part lies wholly beyond
// z_far, and never one that cone_coverage would keep.
TEST(ConeMayTouch, FarEndTestNeverRejectsAHitOfAFiniteCone) {
  std::mt19937_64 rng(47);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u01(0, 1);
  int covered = 0, wrong = 0, rejected_at_far_end = 0;
  for (const char* name : {"teapot", "mount", "gears"}) {
    const Scene s = load_scene(std::string(CT_SHARED_DIR) + "/spd/" + name + ".nff");
    for (int k = 0; k < 3000; ++k) {
      const uint32_t target = static_cast<uint32_t>(s.spheres.size() + rng() % s.polygons.size());
      const Polygon& tp = s.polygons[s.local_index(target)];
      const double spread = std::exp(std::log(1e-7) + (std::log(0.3) - std::log(1e-7)) * u01(rng));
      Cone cone;
      cone.origin = s.lights.empty() ? s.camera.from : s.lights[k % s.lights.size()].position;
      const Vec3 aim = tp.bound_center + Vec3{g(rng), g(rng), g(rng)} * tp.bound_radius * 0.5;
      cone.dir = normalize(aim - cone.origin);
      cone.tan_spread = std::tan(spread);
      // Ending short of the aim, at it, or past it, by up to the target's size.
      cone.t_max = length(aim - cone.origin) + tp.bound_radius * 2 * (u01(rng) - 0.7);
      ConeFrame f = ConeFrame::from(cone);
      ConeFrame endless = f;
      endless.z_far = INFINITY;
      for (uint32_t p = std::max<uint32_t>(target, 40) - 40; p < std::min(s.prim_count(), target + 40); ++p) {
        const bool may = cone_may_touch(s, f, p);
        rejected_at_far_end += !may && cone_may_touch(s, endless, p);
        ConeHit h;
        ConeCounters cc;
        if (!cone_coverage(s, f, p, CoverageMethod::exact, &h, cc)) continue;
        ++covered;
        if (!may) {
          ++wrong;
          ADD_FAILURE() << name << ": rejected polygon " << p << " with coverage " << h.coverage << " at depth "
                        << h.depth << " of z_far " << f.z_far;
        }
      }
    }
  }
  std::printf("far end: %d covered polygons, %d rejected at the far end, %d wrongly\n", covered, rejected_at_far_end,
              wrong);
  EXPECT_GT(covered, 5000);
  EXPECT_GT(rejected_at_far_end, 1000);  // the test exercises the far-end test
  EXPECT_EQ(wrong, 0);
}

}  // namespace
}  // namespace ct
