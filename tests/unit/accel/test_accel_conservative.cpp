// Culling is conservative: no primitive with coverage > 0 under brute force is missing
// from a strategy's candidates, for random cones from tiny (1e-9 rad) to huge (1.4 rad).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "accel/accel.h"
#include "accel/cone_box.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

Scene random_scene(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-1, 1);
  Scene s = test::empty_scene(8);
  for (int i = 0; i < n; ++i) {
    const Vec3 c{3 * u(rng), 3 * u(rng), 3 * u(rng)};
    const double size = std::exp(-9 + 9.5 * (u(rng) + 1) / 2);  // 1e-4 .. 1.6
    if (i % 2) test::add_sphere(s, c, size);
    else
      test::add_polygon(s, {c, c + Vec3{size * u(rng), size * u(rng), size * u(rng)},
                            c + Vec3{size * u(rng), size * u(rng), size * u(rng)},
                            c + Vec3{size * u(rng), size * u(rng), size * u(rng)} * 0.5});
  }
  s.finalize();
  return s;
}

Cone random_cone(std::mt19937_64& rng, const Vec3& apex, double spread) {
  std::normal_distribution<double> g;
  Cone c;
  c.origin = apex;
  c.dir = normalize(Vec3{g(rng), g(rng), g(rng)});
  c.tan_spread = std::tan(spread);
  return c;
}

// Aims at a primitive so that most cones touch something.
Cone aimed_cone(std::mt19937_64& rng, const Scene& s, const Vec3& apex, double spread) {
  std::normal_distribution<double> g;
  const uint32_t p = static_cast<uint32_t>(rng() % s.prim_count());
  Vec3 target;
  double jitter_scale = 1.5;
  if (s.kind(p) == PrimKind::sphere) {
    target = s.spheres[p].center;
  } else {
    // At the centre, or at a vertex or an edge: fat rays cross prisms near their edges
    // there, where a float ray test could slip between two faces.
    const Polygon& poly = s.polygons[s.local_index(p)];
    const Vec3* v = s.polygon_vertices(poly);
    const uint32_t i = static_cast<uint32_t>(rng() % poly.count);
    const int where = static_cast<int>(rng() % 3);
    target = where == 0 ? poly.bound_center : where == 1 ? v[i] : (v[i] + v[(i + 1) % poly.count]) * 0.5;
    if (where > 0) jitter_scale = 1.0 + (rng() % 2);
  }
  const double jitter = std::tan(spread) * length(target - apex) * jitter_scale;
  Cone c;
  c.origin = apex;
  c.dir = normalize(target + Vec3{g(rng), g(rng), g(rng)} * jitter - apex);
  c.tan_spread = std::tan(spread);
  return c;
}

std::set<uint32_t> candidates(const Accel& a, const ConeFrame& f, ConeKind kind) {
  std::set<uint32_t> out;
  auto visit = [&](uint32_t p) { out.insert(p); };
  ConeCounters counted;
  a.cone_candidates(f, kind, CandidateSink(visit), counted);
  return out;
}

TEST(Conservative, NoTouchedPrimitiveIsMissing) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1, 1);
  const double spreads[] = {1e-9, 1e-6, 1e-3, 0.05, 0.4, 1.0, 1.4};
  int touched = 0, missing = 0;
  for (int scene_trial = 0; scene_trial < 4; ++scene_trial) {
    const Scene s = random_scene(rng, 300);
    const std::unique_ptr<Accel> brute = make_brute_force_accel(s);
    for (double spread : spreads) {
      // Some apexes sit on a polygon (inside its fat-ray prism, which then no face of it
      // may reveal): the culler must still hand that polygon to every cone.
      Vec3 apex{6 * u(rng), 6 * u(rng), 6 * u(rng)};
      if (rng() % 3 == 0) apex = s.vertices[s.polygons[rng() % s.polygons.size()].first];
      const CullingHints hints{apex, std::tan(spread)};
      const std::unique_ptr<Accel> box = make_accel(AccelKind::embree_box, s, hints);
      const std::unique_ptr<Accel> fat = make_accel(AccelKind::embree_fatray, s, hints);
      for (int k = 0; k < 400; ++k) {
        const Cone cone = k % 2 ? random_cone(rng, apex, spread) : aimed_cone(rng, s, apex, spread);
        const ConeFrame f = ConeFrame::from(cone);
        const std::set<uint32_t> cb = candidates(*box, f, ConeKind::shadow);
        const std::set<uint32_t> cf = candidates(*fat, f, ConeKind::primary);
        for (uint32_t p = 0; p < s.prim_count(); ++p) {
          ConeHit h;
          ConeCounters cc;
          if (!cone_coverage(s, f, p, CoverageMethod::exact, &h, cc)) continue;
          ++touched;
          if (!cb.count(p)) {
            ++missing;
            ADD_FAILURE() << "embree-box lost prim " << p << " at spread " << spread << " coverage " << h.coverage;
          }
          if (!cf.count(p)) {
            ++missing;
            ADD_FAILURE() << "embree-fatray lost prim " << p << " at spread " << spread << " coverage " << h.coverage;
          }
        }
      }
    }
  }
  std::printf("conservativeness: %d touched primitives checked, %d missing\n", touched, missing);
  EXPECT_GT(touched, 1000);
  EXPECT_EQ(missing, 0);
}

TEST(Conservative, ConeBoxTestNeverRejectsATouchedBox) {
  // Boxes of points sampled inside random cones: the test must accept each.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g;
  for (int k = 0; k < 200000; ++k) {
    const double spread = std::exp(std::log(1e-9) + (std::log(1.4) - std::log(1e-9)) * u(rng));
    Cone c;
    c.origin = {g(rng) * 100, g(rng) * 100, g(rng) * 100};
    c.dir = normalize(Vec3{g(rng), g(rng), g(rng)});
    c.tan_spread = std::tan(spread);
    const ConeFrame f = ConeFrame::from(c);
    const double t = std::exp(std::log(1e-4) + (std::log(1e7) - std::log(1e-4)) * u(rng));
    const double r = std::sqrt(u(rng)) * t * f.tan_a, phi = 2 * M_PI * u(rng);
    const Vec3 p = f.apex + f.frame.to_world({r * std::cos(phi), r * std::sin(phi), t});
    const Vec3 e{u(rng) * t * 0.1, u(rng) * t * 0.1, u(rng) * t * 0.1};
    const Vec3 shift{(u(rng) - 0.5) * e.x, (u(rng) - 0.5) * e.y, (u(rng) - 0.5) * e.z};
    ASSERT_TRUE(cone_may_touch_box(f, p - e * 0.5 + shift, p + e * 0.5 + shift)) << k;
  }
}

}  // namespace
}  // namespace ct
