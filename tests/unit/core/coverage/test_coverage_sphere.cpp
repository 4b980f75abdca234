// Sphere coverage against the oracle over random configurations, closed-form cases, and the
// shading point (inside the covered part).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/coverage/coverage.h"
#include "core/coverage/coverage_detail.h"
#include "tests/unit/core/coverage/coverage_oracle.h"
#include "tests/unit/core/coverage/test_coverage_configs.h"

namespace ct {
namespace {

using testcfg::make_cone;

// The approx method's documented bounds by spread band (a < 1e-3, < 0.1, < 0.5, <= 1.4):
// planar models, so they grow with the spread (measured: 1.1e-4, 8e-3, 4.6e-2, 0.11).
constexpr double kApproxSphereBound[testcfg::ErrorTable::kBands] = {3e-4, 0.015, 0.08, 0.2};

TEST(CoverageSphere, MatchesOracleOverRandomConfigurations) {
  testcfg::Rng rng(20240601);
  testcfg::ErrorTable table;
  for (int i = 0; i < 4000; ++i) {
    const auto c = testcfg::random_sphere(rng);
    const double ref = static_cast<double>(oracle::sphere(c.cone, c.center, c.radius).fraction);
    const Coverage ex = coverage_sphere(c.cone, c.center, c.radius, CoverageMethod::exact);
    const Coverage ap = coverage_sphere(c.cone, c.center, c.radius, CoverageMethod::approx);
    ASSERT_TRUE(ex.fraction >= 0 && ex.fraction <= 1) << i;
    ASSERT_TRUE(ap.fraction >= 0 && ap.fraction <= 1) << i;
    const double e_ex = std::fabs(ex.fraction - ref), e_ap = std::fabs(ap.fraction - ref);
    table.add(c.cone.half_angle, e_ex, e_ap);
    EXPECT_LE(e_ex, 1e-6) << "config " << i << " (" << c.kind << ") a=" << c.cone.half_angle << " oracle " << ref
                          << " exact " << ex.fraction;
    EXPECT_LE(e_ap, kApproxSphereBound[testcfg::ErrorTable::band(c.cone.half_angle)])
        << "config " << i << " (" << c.kind << ") a=" << c.cone.half_angle;
  }
  table.print("sphere, 4000 random configurations");
}

TEST(CoverageSphere, ClosedFormCases) {
  const ConeFrame cone = make_cone(0.3, {1, 2, 3}, normalize(Vec3{0.2, 1, -0.4}));
  // Apex inside: 1. Centred on the axis, smaller than the cone: cap ratio. Far off: 0.
  EXPECT_EQ(coverage_sphere(cone, cone.apex + Vec3{0.1, 0, 0}, 1.0, CoverageMethod::exact).fraction, 1.0);
  const double d = 10, beta = 0.1;
  const double expect = (1 - std::cos(beta)) / (1 - std::cos(0.3));
  EXPECT_NEAR(coverage_sphere(cone, cone.apex + cone.frame.w * d, d * std::sin(beta), CoverageMethod::exact).fraction,
              expect, 1e-13);
  EXPECT_EQ(coverage_sphere(cone, cone.apex - cone.frame.w * d, 1.0, CoverageMethod::exact).fraction, 0.0);
  // Containing the whole cone.
  EXPECT_EQ(coverage_sphere(cone, cone.apex + cone.frame.w * d, d * std::sin(0.5), CoverageMethod::exact).fraction,
            1.0);
}

TEST(CoverageSphere, HalfCoveredWhenTheSilhouetteIsAGreatCircleThroughTheAxis) {
  // As beta -> pi/2 with the silhouette through the axis, the cap is cut in half by a near
  // great circle; here a sphere of huge radius touching the axis line at distance 1.
  for (double a : {1e-6, 1e-2, 0.7}) {
    const ConeFrame cone = make_cone(a, {0, 0, 0}, {0, 0, 1});
    const double R = 1e6;
    const Coverage c = coverage_sphere(cone, {R, 0, 1}, R, CoverageMethod::exact);
    const double ref = static_cast<double>(oracle::sphere(cone, {R, 0, 1}, R).fraction);
    EXPECT_NEAR(c.fraction, ref, 1e-9) << a;
    EXPECT_NEAR(c.fraction, 0.5, 1e-5) << a;
  }
}

TEST(CoverageSphere, CentroidLiesInsideTheCoveredPart) {
  testcfg::Rng rng(99);
  int checked = 0;
  for (int i = 0; i < 3000; ++i) {
    const auto c = testcfg::random_sphere(rng);
    for (CoverageMethod m : {CoverageMethod::exact, CoverageMethod::approx}) {
      const Coverage cov = coverage_sphere(c.cone, c.center, c.radius, m);
      if (cov.fraction <= 0) {
        EXPECT_EQ(cov.cx, 0.0);
        EXPECT_EQ(cov.cy, 0.0);
        continue;
      }
      // Only where the true coverage is partial and the approx agrees it is non-empty.
      const double ref = static_cast<double>(oracle::sphere(c.cone, c.center, c.radius).fraction);
      if (ref < 1e-9 || cov.fraction >= 1) continue;
      ++checked;
      const double r2 = cov.cx * cov.cx + cov.cy * cov.cy;
      EXPECT_LE(r2, 1.0) << i;
      EXPECT_TRUE(oracle::sphere_hit(c.cone, c.center, c.radius, cov.cx, cov.cy))
          << "config " << i << " (" << c.kind << ") a=" << c.cone.half_angle << " f=" << cov.fraction << " c=("
          << cov.cx << ", " << cov.cy << ")";
    }
  }
  EXPECT_GT(checked, 2000);
}

}  // namespace
}  // namespace ct
