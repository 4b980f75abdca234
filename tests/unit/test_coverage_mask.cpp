// Coverage masks: the full/empty rules, agreement of every bit with an independent 3D hit
// test at the published sample positions, popcount against the fraction, and crack-free
// masks for abutting triangles.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/coverage.h"
#include "tests/unit/coverage_oracle.h"
#include "tests/unit/test_coverage_configs.h"

namespace ct {
namespace {

using testcfg::make_cone;

int popcount(CoverageMask m) { return std::popcount(m); }

TEST(CoverageMask, FullAndEmptyFollowTheFraction) {
  testcfg::Rng rng(41);
  int full = 0, empty = 0;
  for (int i = 0; i < 3000; ++i) {
    const auto s = testcfg::random_sphere(rng);
    const auto p = testcfg::random_plane(rng);
    const auto g = testcfg::random_polygon(rng);
    for (CoverageMethod m : {CoverageMethod::exact, CoverageMethod::approx}) {
      const Coverage cs = coverage_sphere(s.cone, s.center, s.radius, m, true);
      const Coverage cp = coverage_plane(p.cone, p.point, p.normal, m, true);
      const Coverage cg = coverage_polygon(g.cone, g.v.data(), static_cast<int>(g.v.size()), m, true);
      for (const Coverage* c : {&cs, &cp, &cg}) {
        if (c->fraction == 1) {
          EXPECT_EQ(c->mask, kFullMask) << i;
          ++full;
        }
        if (c->fraction == 0) {
          EXPECT_EQ(c->mask, 0u) << i;
          ++empty;
        }
      }
    }
  }
  EXPECT_GT(full, 500);
  EXPECT_GT(empty, 500);
}

TEST(CoverageMask, NotRequestedMeansEmpty) {
  const ConeFrame cone = make_cone(0.1, {0, 0, 0}, {0, 0, 1});
  EXPECT_EQ(coverage_plane(cone, {0, 0, 1}, {1, 0, 0}, CoverageMethod::exact).mask, 0u);
}

TEST(CoverageMask, EveryBitAgreesWithADirectHitTest) {
  testcfg::Rng rng(42);
  int bits = 0, mismatches = 0;
  for (int i = 0; i < 1500; ++i) {
    const auto s = testcfg::random_sphere(rng);
    const auto p = testcfg::random_plane(rng);
    const auto g = testcfg::random_polygon(rng);
    const int n = static_cast<int>(g.v.size());
    const Coverage cs = coverage_sphere(s.cone, s.center, s.radius, CoverageMethod::exact, true);
    const Coverage cp = coverage_plane(p.cone, p.point, p.normal, CoverageMethod::exact, true);
    const Coverage cg = coverage_polygon(g.cone, g.v.data(), n, CoverageMethod::exact, true);
    for (int k = 0; k < kMaskSamples; ++k) {
      if (cs.fraction > 0 && cs.fraction < 1) {
        const TangentPoint q = coverage_mask_sample(s.cone, k);
        mismatches += ((cs.mask >> k) & 1) != oracle::sphere_hit(s.cone, s.center, s.radius, q.x, q.y), ++bits;
      }
      if (cp.fraction > 0 && cp.fraction < 1) {
        const TangentPoint q = coverage_mask_sample(p.cone, k);
        mismatches += ((cp.mask >> k) & 1) != oracle::plane_hit(p.cone, p.point, p.normal, q.x, q.y), ++bits;
      }
      if (cg.fraction > 0 && cg.fraction < 1) {
        const TangentPoint q = coverage_mask_sample(g.cone, k);
        mismatches += ((cg.mask >> k) & 1) != oracle::polygon_hit(g.cone, g.v.data(), n, q.x, q.y), ++bits;
      }
    }
  }
  std::printf("mask bits vs 3D hit tests: %d mismatches in %d bits\n", mismatches, bits);
  EXPECT_GT(bits, 50000);
  // A sample within rounding of a boundary may go either way; nothing else may differ.
  EXPECT_LE(mismatches, bits / 20000);
}

TEST(CoverageMask, PopcountTracksTheFractionForBigOverlaps) {
  testcfg::Rng rng(43);
  double worst_plane = 0, worst_sphere = 0;
  for (int i = 0; i < 4000; ++i) {
    const auto p = testcfg::random_plane(rng, 1e-6, 1.4);
    const Coverage c = coverage_plane(p.cone, p.point, p.normal, CoverageMethod::exact, true);
    if (c.fraction > 0.2 && c.fraction < 0.8) worst_plane = std::fmax(worst_plane, std::fabs(popcount(c.mask) / 64.0 - c.fraction));
    const auto s = testcfg::random_sphere(rng, 1e-6, 1.4);
    const Coverage d = coverage_sphere(s.cone, s.center, s.radius, CoverageMethod::exact, true);
    if (d.fraction > 0.2 && d.fraction < 0.8) worst_sphere = std::fmax(worst_sphere, std::fabs(popcount(d.mask) / 64.0 - d.fraction));
  }
  std::printf("|popcount/64 - fraction| for fractions in (0.2, 0.8): planes %.3f, spheres %.3f\n",
              worst_plane, worst_sphere);
  EXPECT_LE(worst_plane, 0.06);
  EXPECT_LE(worst_sphere, 0.08);
}

TEST(CoverageMask, AbuttingTrianglesHaveDisjointMasksCoveringTheirUnion) {
  testcfg::Rng rng(44);
  int split_samples = 0;
  for (int i = 0; i < 3000; ++i) {
    const ConeFrame cone = testcfg::random_cone(rng, 1e-7, 1.3);
    // A square in the tangent plane (sometimes much larger than the cone: clipped), on a
    // tilted plane in 3D; its diagonal passes near the axis, often exactly through a sample.
    const double half = rng.log_uniform(0.3, 20), ang = rng.uniform(0, 2 * M_PI);
    double cx = rng.uniform(-0.5, 0.5), cy = rng.uniform(-0.5, 0.5);
    if (i % 2 == 0) {  // put the diagonal's midpoint on a sample
      const TangentPoint s = coverage_mask_sample(cone, rng.integer(0, kMaskSamples - 1));
      cx = s.x, cy = s.y;
    }
    std::vector<double> xy;
    for (int k = 0; k < 4; ++k) {
      const double t = ang + k * M_PI / 2;
      xy.push_back(cx + half * std::cos(t)), xy.push_back(cy + half * std::sin(t));
    }
    const Vec3 n{rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), 1};
    const double depth = rng.log_uniform(1e-2, 1e3);
    std::vector<Vec3> v;
    for (int k = 0; k < 4; ++k) {
      const Vec3 dir{cone.tan_a * xy[2 * k], cone.tan_a * xy[2 * k + 1], 1};
      const double nd = dot(n, dir);
      if (!(nd > 0)) break;
      v.push_back(cone.apex + cone.frame.to_world(dir * (depth / nd)));
    }
    if (v.size() != 4) continue;
    const Vec3 t1[3] = {v[0], v[1], v[2]}, t2[3] = {v[0], v[2], v[3]};
    const Vec3 t2r[3] = {v[2], v[0], v[3]};  // the same triangle, shared edge traversed the other way
    const Coverage sq = coverage_polygon(cone, v.data(), 4, CoverageMethod::exact, true);
    const Coverage a = coverage_polygon(cone, t1, 3, CoverageMethod::exact, true);
    const Coverage b = coverage_polygon(cone, t2, 3, CoverageMethod::exact, true);
    const Coverage br = coverage_polygon(cone, t2r, 3, CoverageMethod::exact, true);
    EXPECT_NEAR(a.fraction + b.fraction, sq.fraction, 1e-12) << i;
    EXPECT_EQ(a.mask & b.mask, 0u) << i;
    EXPECT_EQ(a.mask | b.mask, sq.mask) << i;
    EXPECT_EQ(b.mask, br.mask) << i;
    split_samples += a.mask != 0 && b.mask != 0;
  }
  EXPECT_GT(split_samples, 1000);
}

}  // namespace
}  // namespace ct
