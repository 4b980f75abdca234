// Polygon coverage against the oracle over random configurations (triangles, convex and
// non-convex polygons, polygons behind the apex, clipped by z_near), invariances, and the
// shading point.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "core/coverage/coverage.h"
#include "core/coverage/coverage_detail.h"
#include "tests/unit/core/coverage/coverage_oracle.h"
#include "tests/unit/core/coverage/test_coverage_configs.h"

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
    EXPECT_LE(e_ex, 1e-6) << "config " << i << " (" << c.kind << ") a=" << c.cone.half_angle << " oracle " << ref
                          << " exact " << ex.fraction;
    EXPECT_LE(e_ap, kApproxPolygonBound[testcfg::ErrorTable::band(c.cone.half_angle)])
        << "config " << i << " (" << c.kind << ") a=" << c.cone.half_angle;
  }
  table.print("polygon, 4000 random configurations");
}

// Polygons of 8 to 144 vertices (regular, and gear-like with teeth: non-convex) take a
// shortcut when they hold the whole cone: it must agree with the oracle there, near their
// edges and at grazing angles, and report a full mask.
TEST(CoveragePolygon, BigPolygonsHoldingTheConeMatchTheOracle) {
  std::mt19937_64 rng(144);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g;
  int full = 0, partial = 0;
  for (int i = 0; i < 2000; ++i) {
    // 4 .. 144 vertices (the shortcut's size test for fewer than 8, its vertex count above),
    // and some triangles.
    const int teeth = 2 + static_cast<int>(rng() % 35);
    const bool gear = i % 2 && teeth > 2, triangle = i % 7 == 3;
    const Vec3 centre{g(rng) * 10, g(rng) * 10, g(rng) * 10};
    const Frame f = Frame::from_w(normalize(Vec3{g(rng), g(rng), g(rng)}));
    const double radius = std::exp(std::log(1e-3) + std::log(1e6) * u(rng));
    std::vector<Vec3> v;
    const int corners = triangle ? 3 : 2 * teeth;
    for (int k = 0; k < corners; ++k) {
      const double phi = 2 * M_PI * k / corners, r = radius * (gear && k % 2 ? 0.8 : 1.0);
      v.push_back(centre + (f.u * std::cos(phi) + f.v * std::sin(phi)) * r);
    }
    // Aim at a point of the polygon's disk from a distance, some from nearly edge-on.
    const double rr = radius * std::sqrt(u(rng)), phi = 2 * M_PI * u(rng);
    const Vec3 target = centre + (f.u * std::cos(phi) + f.v * std::sin(phi)) * rr;
    const double elevation = i % 5 == 0 ? 1e-3 + 0.05 * u(rng) : 0.1 + 1.4 * u(rng);
    const Vec3 out = normalize(f.u * std::cos(2 * M_PI * u(rng)) + f.v * std::sin(2 * M_PI * u(rng))) *
                         std::cos(elevation) +
                     f.w * (std::sin(elevation) * (i % 3 ? 1 : -1));
    const Vec3 apex = target + out * radius * std::exp(std::log(0.1) + std::log(1e3) * u(rng));
    const double a = std::exp(std::log(1e-6) + std::log(3e5) * u(rng));  // 1e-6 .. 0.3 rad
    const ConeFrame cone = make_cone(a, apex, normalize(target - apex));
    const int n = static_cast<int>(v.size());
    const double ref = static_cast<double>(oracle::polygon(cone, v.data(), n).fraction);
    const Coverage ex = coverage_polygon(cone, v.data(), n, CoverageMethod::exact, true);
    EXPECT_LE(std::fabs(ex.fraction - ref), 1e-6) << "config " << i << " n=" << n << " a=" << a << " oracle " << ref;
    if (ex.fraction == 1.0) {
      ++full;
      EXPECT_EQ(ex.mask, kFullMask) << i;
    } else if (ex.fraction > 0) {
      ++partial;
    }
  }
  std::printf("big polygons: %d wholly covered cones, %d partly\n", full, partial);
  EXPECT_GT(full, 400);
  EXPECT_GT(partial, 200);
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
          << "config " << i << " (" << c.kind << ") a=" << c.cone.half_angle << " f=" << cov.fraction << " c=("
          << cov.cx << ", " << cov.cy << ")";
    }
  }
  EXPECT_GT(checked, 1000);
}

// Triangles much larger than the cone (vertices out to 1000 cone radii: beyond the 64 radii
// the projection keeps, so some are clipped in 3D), an edge crossing the cone or cutting a
// sliver off its rim: against the oracle, in absolute terms and relative to small fractions.
TEST(CoveragePolygon, LongEdgesMatchTheOracle) {
  testcfg::Rng rng(1619);
  double worst_abs = 0, worst_rel = 0;
  int small = 0, clipped = 0;
  for (int i = 0; i < 1500; ++i) {
    const ConeFrame cone = testcfg::random_cone(rng, 1e-6, 1.4);
    const double T = cone.tan_a, R = rng.log_uniform(2, 1000);
    // The edge at signed distance h (cone radii) from the axis; a sliver when |h| ~ 1.
    const double h = rng.chance(0.5) ? rng.uniform(-1.02, 1.02)
                                     : (rng.chance(0.5) ? 1 : -1) * (1 - rng.log_uniform(1e-9, 1e-2));
    const double ang = rng.uniform(0, 2 * M_PI), ex = std::cos(ang), ey = std::sin(ang), nx = -ey, ny = ex;
    const double t1 = -R * rng.uniform(0.3, 1), t2 = R * rng.uniform(0.3, 1);
    const double far = h + (rng.chance(0.5) ? 1 : -1) * R * rng.uniform(0.5, 1), along = rng.uniform(-0.5, 0.5) * R;
    const double xy[6] = {h * nx + t1 * ex, h * ny + t1 * ey,      h * nx + t2 * ex,
                          h * ny + t2 * ey, far * nx + along * ex, far * ny + along * ey};
    const double tilt = rng.uniform(0, 1.0), az = rng.uniform(0, 2 * M_PI);
    const Vec3 pn{std::sin(tilt) * std::cos(az), std::sin(tilt) * std::sin(az), std::cos(tilt)};
    const double depth = rng.log_uniform(1e-2, 1e3);
    std::vector<Vec3> v;
    for (int k = 0; k < 3; ++k) {
      const Vec3 dir{T * xy[2 * k], T * xy[2 * k + 1], 1};
      const double nd = dot(pn, dir);
      if (!(nd > 0.05)) break;
      v.push_back(cone.apex + cone.frame.to_world(dir * (depth * pn.z / nd)));
    }
    if (v.size() != 3) continue;
    clipped += R > 64 * 1.2;
    const double f = coverage_polygon(cone, v.data(), 3, CoverageMethod::exact).fraction;
    const double ref = static_cast<double>(oracle::polygon(cone, v.data(), 3, 1e-16L).fraction);
    const double e = std::fabs(f - ref);
    worst_abs = std::fmax(worst_abs, e);
    EXPECT_LE(e, 1e-9) << i << " a=" << cone.half_angle << " R=" << R << " h=" << h;
    if (ref > 1e-12 && ref < 1e-4) {
      ++small;
      worst_rel = std::fmax(worst_rel, e / ref);
      EXPECT_LE(e / ref, 0.01) << i << " a=" << cone.half_angle << " R=" << R << " h=" << h;
    }
  }
  std::printf("long edges: max |exact - oracle| %.2e, small fractions (%d) max relative %.2e\n", worst_abs, small,
              worst_rel);
  EXPECT_GT(small, 100);
  EXPECT_GT(clipped, 200);
}

// The fan multiplies each kind of piece together and takes one atan2 of each product, counting
// turns; against one atan2 per piece, summed (the direct evaluation of the same pieces), on
// polygons given in tangent coordinates: random ones out to 64 radii, ones around the disk
// (turns), stars winding around it, and symmetric ones whose products land exactly on the
// axes (signed zeros).
TEST(CoveragePolygon, FanProductsEqualPerPieceSums) {
  using namespace coverage_detail;
  struct PerPiece {
    double t2, inv_versin, inv_cos, solid = 0;
    void sector(const FanPoint& u, const FanPoint& v) {
      solid += std::atan2(u.x * v.y - u.y * v.x, u.x * v.x + u.y * v.y);
    }
    double lift(const FanPoint& p) const { return p.r == 1.0 ? inv_cos : std::sqrt(1.0 + t2 * p.r * p.r); }
    void triangle(const FanPoint& p, const FanPoint& q) {
      const double nb = lift(p), nc = lift(q);
      solid += 2.0 *
               std::atan(t2 * (p.x * q.y - p.y * q.x) / (nb * nc + nb + nc + 1.0 + t2 * (p.x * q.x + p.y * q.y))) *
               inv_versin;
    }
  };
  testcfg::Rng rng(1620);
  double worst = 0;
  int around = 0;
  for (int i = 0; i < 6000; ++i) {
    const ConeFrame cone = make_cone(rng.log_uniform(1e-7, 1.4), {0, 0, 0}, {0, 0, 1});
    std::vector<double> xy;
    const int kind = i % 4;
    if (kind == 0) {
      const double s = rng.log_uniform(0.1, 60);
      xy = testcfg::convex_outline(rng, rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), s, rng.integer(3, 8));
    } else if (kind == 1) {
      xy = testcfg::star_outline(rng, rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.log_uniform(0.5, 30),
                                 2 * rng.integer(3, 7));
    } else {
      // Regular polygons around the axis, some turned by a multiple of pi / 2 (exact axes).
      const int n = rng.integer(3, 9);
      const double r = kind == 2 ? rng.log_uniform(1.2, 60) : rng.uniform(0.5, 3);
      const double phase = rng.chance(0.5) ? 0.0 : rng.uniform(0, 2 * M_PI);
      for (int k = 0; k < n; ++k) {
        const double t = phase + 2 * M_PI * k / n;
        const int q = static_cast<int>(std::lround(t / (M_PI / 2)));
        const bool on_axis = phase == 0 && std::fabs(t - q * (M_PI / 2)) < 1e-12;
        const double c = on_axis ? (q % 4 == 0 ? 1 : q % 4 == 2 ? -1 : 0) : std::cos(t);
        const double sn = on_axis ? (q % 4 == 1 ? 1 : q % 4 == 3 ? -1 : 0) : std::sin(t);
        xy.push_back(r * c), xy.push_back(r * sn);
      }
      if (rng.chance(0.5)) {  // either winding
        std::vector<double> rev;
        for (size_t k = xy.size(); k >= 2; k -= 2) rev.push_back(xy[k - 2]), rev.push_back(xy[k - 1]);
        xy = rev;
      }
    }
    ProjectedPolygon poly;
    const int n = static_cast<int>(xy.size() / 2);
    TangentPoint* p = poly.resize(n);
    for (int k = 0; k < n; ++k) p[k] = {xy[2 * k], xy[2 * k + 1]};
    PerPiece ref{cone.tan_a * cone.tan_a, 1.0 / cone.versin_a, cone.inv_cos_a};
    split_edges_by_unit_circle(poly, ref);
    const FanSum fan = polygon_disk_fan(cone, poly);
    const double e = std::fabs(fan.solid - ref.solid);
    worst = std::fmax(worst, e);
    ASSERT_LE(e, 1e-12 * (1 + std::fabs(ref.solid))) << i << " kind " << kind << " a=" << cone.half_angle;
    around += std::fabs(ref.solid) > 3;
  }
  std::printf("fan products vs per-piece sums: max |diff| %.2e (%d around the axis)\n", worst, around);
  EXPECT_GT(around, 1000);
}

}  // namespace
}  // namespace ct
