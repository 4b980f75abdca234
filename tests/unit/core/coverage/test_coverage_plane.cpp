// Plane coverage against the oracle over random configurations, closed-form cases, and the
// shading point.
#include <gtest/gtest.h>

#include <cmath>

#include "core/coverage/coverage.h"
#include "tests/unit/core/coverage/coverage_oracle.h"
#include "tests/unit/core/coverage/test_coverage_configs.h"

namespace ct {
namespace {

using testcfg::make_cone;

// The approx method's documented bounds by spread band (a < 1e-3, < 0.1, < 0.5, <= 1.4):
// the polynomial's 2.5e-5, then the planar model's error (measured: 2.5e-5, 1.6e-4, 4.3e-3,
// 4.2e-2).
constexpr double kApproxPlaneBound[testcfg::ErrorTable::kBands] = {5e-5, 5e-4, 0.01, 0.06};

TEST(CoveragePlane, MatchesOracleOverRandomConfigurations) {
  testcfg::Rng rng(314159);
  testcfg::ErrorTable table;
  for (int i = 0; i < 4000; ++i) {
    const auto c = testcfg::random_plane(rng);
    const double ref = static_cast<double>(oracle::plane(c.cone, c.point, c.normal).fraction);
    const Coverage ex = coverage_plane(c.cone, c.point, c.normal, CoverageMethod::exact);
    const Coverage ap = coverage_plane(c.cone, c.point, c.normal, CoverageMethod::approx);
    ASSERT_TRUE(ex.fraction >= 0 && ex.fraction <= 1) << i;
    ASSERT_TRUE(ap.fraction >= 0 && ap.fraction <= 1) << i;
    const double e_ex = std::fabs(ex.fraction - ref), e_ap = std::fabs(ap.fraction - ref);
    table.add(c.cone.half_angle, e_ex, e_ap);
    EXPECT_LE(e_ex, 1e-6) << "config " << i << " (" << c.kind << ") a=" << c.cone.half_angle;
    EXPECT_LE(e_ap, kApproxPlaneBound[testcfg::ErrorTable::band(c.cone.half_angle)])
        << "config " << i << " (" << c.kind << ") a=" << c.cone.half_angle;
  }
  table.print("plane, 4000 random configurations");
}

TEST(CoveragePlane, ClosedFormCases) {
  const ConeFrame cone = make_cone(0.4, {3, -1, 2}, normalize(Vec3{1, 1, 1}));
  const Vec3 w = cone.frame.w, u = cone.frame.u;
  // Plane containing the axis: half. Facing the cone head-on: 1. Behind: 0. Apex on it: 0.
  EXPECT_NEAR(coverage_plane(cone, cone.apex + u * 2.0, u, CoverageMethod::exact).fraction, 0.5, 1e-15);
  EXPECT_EQ(coverage_plane(cone, cone.apex + w * 5.0, w, CoverageMethod::exact).fraction, 1.0);
  EXPECT_EQ(coverage_plane(cone, cone.apex - w * 5.0, w, CoverageMethod::exact).fraction, 0.0);
  EXPECT_EQ(coverage_plane(cone, cone.apex, u, CoverageMethod::exact).fraction, 0.0);
  // Two-sided: the normal's sign does not matter.
  const Vec3 n = normalize(u + w * 0.1);
  EXPECT_EQ(coverage_plane(cone, cone.apex + n, n, CoverageMethod::exact).fraction,
            coverage_plane(cone, cone.apex + n, -n, CoverageMethod::exact).fraction);
}

TEST(CoveragePlane, CentroidLiesInsideTheCoveredPart) {
  testcfg::Rng rng(2718);
  int checked = 0;
  for (int i = 0; i < 3000; ++i) {
    const auto c = testcfg::random_plane(rng);
    for (CoverageMethod m : {CoverageMethod::exact, CoverageMethod::approx}) {
      const Coverage cov = coverage_plane(c.cone, c.point, c.normal, m);
      if (cov.fraction <= 0 || cov.fraction >= 1) continue;
      ++checked;
      EXPECT_LE(cov.cx * cov.cx + cov.cy * cov.cy, 1.0) << i;
      EXPECT_TRUE(oracle::plane_hit(c.cone, c.point, c.normal, cov.cx, cov.cy))
          << "config " << i << " a=" << c.cone.half_angle << " f=" << cov.fraction;
    }
  }
  EXPECT_GT(checked, 2000);
}

}  // namespace
}  // namespace ct
