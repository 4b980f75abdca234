// Polygon coverage against the oracle over random configurations (triangles, convex and
// non-convex polygons, polygons behind the apex, clipped by z_near), invariances, and the
// shading point.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/coverage.h"
#include "tests/unit/coverage_oracle.h"
#include "tests/unit/test_coverage_configs.h"

namespace ct {
namespace {

using testcfg::make_cone;

// The approx method's documented bounds by spread band (a < 1e-3, < 0.1, < 0.5, <= 1.4):
// planar measure in the tangent plane (measured: 2.5e-5, 7.4e-4, 1.7e-2, 9.4e-2).
constexpr double kApproxPolygonBound[testcfg::ErrorTable::kBands] = {5e-5, 2e-3, 0.03, 0.15};

TEST(CoveragePolygon, MatchesOracleOverRandomConfigurations) {
  testcfg::Rng rng(1618);
  testcfg::ErrorTable table, table_no_inner;
  for (int i = 0; i < 4000; ++i) {
    const auto c = testcfg::random_polygon(rng);
    const int n = static_cast<int>(c.v.size());
    const double ref = static_cast<double>(oracle::polygon(c.cone, c.v.data(), n).fraction);
    const Coverage ex = coverage_polygon(c.cone, c.v.data(), n, CoverageMethod::exact);
    const Coverage ap = coverage_polygon(c.cone, c.v.data(), n, CoverageMethod::approx);
    ASSERT_TRUE(ex.fraction >= 0 && ex.fraction <= 1) << i;
    ASSERT_TRUE(ap.fraction >= 0 && ap.fraction <= 1) << i;
    const double e_ex = std::fabs(ex.fraction - ref), e_ap = std::fabs(ap.fraction - ref);
    table.add(c.cone.half_angle, e_ex, e_ap);
    EXPECT_LE(e_ex, 1e-6) << "config " << i << " (" << c.kind << ") a=" << c.cone.half_angle
                          << " oracle " << ref << " exact " << ex.fraction;
    EXPECT_LE(e_ap, kApproxPolygonBound[testcfg::ErrorTable::band(c.cone.half_angle)])
        << "config " << i << " (" << c.kind << ") a=" << c.cone.half_angle;
  }
  table.print("polygon, 4000 random configurations");
}

TEST(CoveragePolygon, WindingAndStartVertexDoNotMatter) {
  testcfg::Rng rng(5);
  for (int i = 0; i < 500; ++i) {
    auto c = testcfg::random_polygon(rng);
    const int n = static_cast<int>(c.v.size());
    const double f = coverage_polygon(c.cone, c.v.data(), n, CoverageMethod::exact).fraction;
    std::reverse(c.v.begin(), c.v.end());
    EXPECT_NEAR(coverage_polygon(c.cone, c.v.data(), n, CoverageMethod::exact).fraction, f, 1e-13) << i;
    std::rotate(c.v.begin(), c.v.begin() + 1, c.v.end());
    EXPECT_NEAR(coverage_polygon(c.cone, c.v.data(), n, CoverageMethod::exact).fraction, f, 1e-13) << i;
  }
}

TEST(CoveragePolygon, PiecesOfASplitPolygonAddUp) {
  // A convex polygon fanned into triangles from vertex 0: the fractions add up exactly
  // (non-overlapping pieces), whatever the clipping.
  testcfg::Rng rng(8);
  int tested = 0;
  for (int i = 0; i < 2000 && tested < 300; ++i) {
    const auto c = testcfg::random_polygon(rng);
    if (c.kind != "convex") continue;
    ++tested;
    const int n = static_cast<int>(c.v.size());
    const double whole = coverage_polygon(c.cone, c.v.data(), n, CoverageMethod::exact).fraction;
    double sum = 0;
    for (int k = 1; k + 1 < n; ++k) {
      const Vec3 tri[3] = {c.v[0], c.v[k], c.v[k + 1]};
      sum += coverage_polygon(c.cone, tri, 3, CoverageMethod::exact).fraction;
    }
    EXPECT_NEAR(sum, whole, 1e-12) << i;
  }
  EXPECT_EQ(tested, 300);
}

TEST(CoveragePolygon, CentroidLiesInsideTheCoveredPartOfConvexPolygons) {
  testcfg::Rng rng(77);
  int checked = 0;
  for (int i = 0; i < 3000; ++i) {
    const auto c = testcfg::random_polygon(rng);
    if (!c.convex) continue;
    const int n = static_cast<int>(c.v.size());
    for (CoverageMethod m : {CoverageMethod::exact, CoverageMethod::approx}) {
      const Coverage cov = coverage_polygon(c.cone, c.v.data(), n, m);
      if (cov.fraction <= 1e-9 || cov.fraction >= 1) continue;
      ++checked;
      EXPECT_LE(cov.cx * cov.cx + cov.cy * cov.cy, 1.0) << i;
      EXPECT_TRUE(oracle::polygon_hit(c.cone, c.v.data(), n, cov.cx, cov.cy))
          << "config " << i << " (" << c.kind << ") a=" << c.cone.half_angle << " f=" << cov.fraction
          << " c=(" << cov.cx << ", " << cov.cy << ")";
    }
  }
  EXPECT_GT(checked, 1000);
}

}  // namespace
}  // namespace ct
