// The coverage kernels at the extremes: spreads 1e-9 .. 1.4 rad, distances 1e-4 .. 1e7,
// grazing planes, the apex inside or on a sphere, tangent contact, degenerate polygons.
// Always finite and in [0, 1]; continuous where the geometry is; at a = 1e-9 equal to the
// planar (circle/circle, circle/half-plane) answer computed in long double.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/coverage/coverage.h"
#include "tests/unit/core/coverage/coverage_oracle.h"
#include "tests/unit/core/coverage/test_coverage_configs.h"

namespace ct {
namespace {

using testcfg::frame_direction;
using testcfg::make_cone;

const CoverageMethod kMethods[] = {CoverageMethod::exact, CoverageMethod::approx};

void expect_valid(const Coverage& c, const char* what) {
  EXPECT_TRUE(std::isfinite(c.fraction) && c.fraction >= 0 && c.fraction <= 1) << what << " " << c.fraction;
  EXPECT_TRUE(std::isfinite(c.cx) && std::isfinite(c.cy)) << what;
  if (c.fraction == 0) {
    EXPECT_TRUE(c.cx == 0 && c.cy == 0) << what;
  }
}

const double kSpreads[] = {0, 1e-9, 1e-7, 1e-5, 1e-3, 0.1, 0.7, 1.4};
const double kDistances[] = {1e-4, 1e-2, 1, 1e3, 1e7};

TEST(CoverageExtremes, SpheresAreFiniteEverywhere) {
  testcfg::Rng rng(61);
  for (double a : kSpreads) {
    const ConeFrame cone = make_cone(a, {1e3, -2e3, 5e2}, normalize(Vec3{0.3, -0.2, 0.9}));
    for (double d : kDistances) {
      for (double beta : {1e-12, 1e-9, 1e-6, 1e-3, 0.3, 1.2, 1.5707}) {
        for (double gamma_over : {0.0, 0.5, 0.999999, 1.0, 1.000001, 2.0}) {
          const double gamma = std::fmin(M_PI, (a + beta) * gamma_over);
          const Vec3 c = cone.apex + frame_direction(cone, gamma, rng.uniform(0, 6.28)) * d;
          for (CoverageMethod m : kMethods)
            expect_valid(coverage_sphere(cone, c, d * std::sin(beta), m, true), "sphere");
        }
      }
      // Apex inside, on the surface (to rounding: either way), just outside.
      for (double k : {0.5, 1.0, 1.0 + 1e-15, 1.0 + 1e-9}) {
        const Vec3 c = cone.apex + frame_direction(cone, 0.7, 1.0) * d;
        for (CoverageMethod m : kMethods) {
          const Coverage cov = coverage_sphere(cone, c, d / k, m, true);
          expect_valid(cov, "sphere at apex");
          if (k < 1.0) {
            EXPECT_EQ(cov.fraction, 1.0);
          }
        }
      }
    }
  }
}

TEST(CoverageExtremes, SphereJustTouchingTheApex) {
  // The apex at distance R (1 + eps) from the centre. The silhouette's angular radius is
  // pi/2 - sqrt(2 eps), known only to ~1e-16 / sqrt(2 eps) from double coordinates: the
  // kernel must match the oracle to that (divided by the spread), and tend to the
  // hemisphere (a plane through the apex, perpendicular to the centre's direction).
  for (double a : {1e-6, 1e-3, 0.5, 1.4}) {
    const ConeFrame cone = make_cone(a, {0, 0, 0}, {0, 0, 1});
    for (double eps : {1e-15, 1e-12, 1e-9, 1e-6}) {
      for (double hr : {-0.5, 0.0, 0.3}) {
        const double gamma = M_PI / 2 - hr * a, R = 1e3;
        const Vec3 n = frame_direction(cone, gamma, 0.4);
        const Vec3 c = n * (R * (1 + eps));
        for (CoverageMethod m : kMethods) expect_valid(coverage_sphere(cone, c, R, m, true), "touching");
        const double f = coverage_sphere(cone, c, R, CoverageMethod::exact).fraction;
        const double ref = static_cast<double>(oracle::sphere(cone, c, R).fraction);
        const double conditioning = 10 * 1.1e-16 / std::sqrt(2 * eps) / a;
        EXPECT_NEAR(f, ref, 1e-9 + conditioning) << a << " " << eps << " " << hr;
        const double hemisphere = coverage_plane(cone, n * 1e-3, n, CoverageMethod::exact).fraction;
        EXPECT_NEAR(f, hemisphere, 2 * std::sqrt(2 * eps) / a + conditioning) << a << " " << eps << " " << hr;
      }
    }
  }
}

TEST(CoverageExtremes, SphereSweptAcrossTheConeEdgeIsContinuous) {
  // Move a sphere sideways across the rim in steps of 1e-6 cone radii: each step may change
  // the fraction by at most (chord length / pi) * step < step (in units of the radius).
  for (double a : {1e-9, 1e-4, 0.3, 1.3}) {
    const ConeFrame cone = make_cone(a, {5, 5, 5}, normalize(Vec3{-1, 2, 0.5}));
    for (double beta_ratio : {0.01, 1.0, 50.0}) {
      const double beta = std::fmin(1.4, a * beta_ratio), d = 100;
      const double R = d * std::sin(beta);
      double prev = -1;
      for (int k = -200; k <= 200; ++k) {
        const double gamma = a + beta + k * 1e-6 * a;  // external tangency at k = 0
        const double f = coverage_sphere(cone, cone.apex + frame_direction(cone, gamma, 2.0) * d, R,
                                         CoverageMethod::exact)
                             .fraction;
        ASSERT_TRUE(f >= 0 && f <= 1);
        if (prev >= 0) {
          EXPECT_LE(std::fabs(f - prev), 2e-6 + 1e-12) << a << " " << beta_ratio << " " << k;
        }
        if (k >= 1) {
          EXPECT_EQ(f, 0.0) << a << " " << k;
        }
        prev = f;
      }
    }
  }
}

TEST(CoverageExtremes, TangentContactFromInsideIsContinuous) {
  // Internal tangency, both ways: the silhouette inside the cone touching its rim, and the
  // cone inside the silhouette touching it.
  for (double a : {1e-9, 1e-3, 0.8}) {
    const ConeFrame cone = make_cone(a, {0, 0, 0}, {0, 0, 1});
    for (double beta : {0.3 * a, 3.0 * a}) {
      if (beta > 1.5) continue;
      const double d = 10, R = d * std::sin(beta);
      double prev = -1;
      for (int k = -100; k <= 100; ++k) {
        const double gamma = std::fabs(a - beta) + k * 1e-7 * a;
        if (gamma < 0) continue;
        const double f = coverage_sphere(cone, frame_direction(cone, gamma, 0) * d, R, CoverageMethod::exact)
                             .fraction;
        if (prev >= 0) {
          EXPECT_LE(std::fabs(f - prev), 1e-6) << a << " " << beta << " " << k;
        }
        prev = f;
      }
    }
  }
}

TEST(CoverageExtremes, SpreadSweepIsContinuousAndPlanarAtTheThinEnd) {
  // Fixed geometries, spread swept from 1e-9 to 1.4 by factors of 1.01: the fraction
  // changes by at most a few times d(ln a) per step. At a = 1e-9 it equals the planar
  // answer in long double.
  struct SphereCaseFixed {
    double beta, gap;  // silhouette radius and axis-to-silhouette gap, as angles
  };
  for (const SphereCaseFixed& g :
       {SphereCaseFixed{1e-9, 0.5e-9}, SphereCaseFixed{0.5, 0.3e-9}, SphereCaseFixed{2e-9, -1e-9}}) {
    const Vec3 dir = frame_direction(make_cone(0.1, {0, 0, 0}, {0, 0, 1}), g.beta + g.gap, 0.3);
    const double d = 1e4;
    const Vec3 c = dir * d;
    const double R = d * std::sin(g.beta);
    double prev = -1;
    for (double a = 1e-9; a <= 1.4; a *= 1.01) {
      const ConeFrame cone = make_cone(a, {0, 0, 0}, {0, 0, 1});
      const double f = coverage_sphere(cone, c, R, CoverageMethod::exact).fraction;
      ASSERT_TRUE(f >= 0 && f <= 1);
      if (prev >= 0) {
        EXPECT_LE(std::fabs(f - prev), 4 * std::log(1.01)) << a;
      }
      prev = f;
    }
    // Planar reference at a = 1e-9: the cone's unit circle against the silhouette's circle
    // in units of the spread (exact to O(a^2)); for the big sphere the silhouette's radius
    // of curvature is tan(beta) / tan(a) ~ 5e8 and its centre that far away.
    const ConeFrame thin = make_cone(1e-9, {0, 0, 0}, {0, 0, 1});
    const double f = coverage_sphere(thin, c, R, CoverageMethod::exact).fraction;
    const oracle::Real T = thin.tan_a, r2 = std::tan(oracle::Real(g.beta)) / T,
                       gap = std::tan(oracle::Real(g.gap)) / T;
    const double ref = static_cast<double>(oracle::planar_lens_fraction(1, r2, gap + r2, gap));
    EXPECT_NEAR(f, ref, 1e-6) << g.beta;
  }
  // A triangle with an edge 0.3e-9 rad from the axis: at a = 1e-9 the circle / half-plane.
  {
    const double e = 0.3e-9;
    const std::vector<Vec3> tri = {{-1, std::tan(e), 1}, {1, std::tan(e), 1}, {0, 5, 1}};
    double prev = -1;
    for (double a = 1e-9; a <= 1.4; a *= 1.01) {
      const ConeFrame cone = make_cone(a, {0, 0, 0}, {0, 0, 1});
      const double f = coverage_polygon(cone, tri.data(), 3, CoverageMethod::exact).fraction;
      ASSERT_TRUE(f >= 0 && f <= 1);
      if (prev >= 0) {
        EXPECT_LE(std::fabs(f - prev), 4 * std::log(1.01)) << a;
      }
      prev = f;
    }
    const ConeFrame thin = make_cone(1e-9, {0, 0, 0}, {0, 0, 1});
    const long double x = std::tan(0.3e-9L) / thin.tan_a;  // the edge at x radii from the centre
    const long double half = (x * std::sqrt(1 - x * x) + std::asin(x)) / 3.141592653589793238L;
    EXPECT_NEAR(coverage_polygon(thin, tri.data(), 3, CoverageMethod::exact).fraction,
                static_cast<double>(0.5L - half), 1e-7);
  }
}

TEST(CoverageExtremes, GrazingPlanes) {
  // The plane's normal nearly perpendicular to the axis: the horizon h from the axis with
  // |h| from 1e-15 to the spread; compared with the oracle.
  for (double a : {1e-9, 1e-6, 1e-3, 0.5, 1.4}) {
    const ConeFrame cone = make_cone(a, {7, -3, 2}, normalize(Vec3{1, 1, -1}));
    for (double hr : {-1.0, -0.999999, -0.5, -1e-6, 0.0, 1e-6, 0.5, 0.999999, 1.0}) {
      for (double d : kDistances) {
        const double h = hr * a;
        const Vec3 m = cone.frame.to_world({std::cos(h), 0, std::sin(h)});
        const Vec3 p = cone.apex + m * d;
        for (CoverageMethod meth : kMethods) expect_valid(coverage_plane(cone, p, m, meth, true), "plane");
        const double f = coverage_plane(cone, p, m, CoverageMethod::exact).fraction;
        const double ref = static_cast<double>(oracle::plane(cone, p, m).fraction);
        EXPECT_NEAR(f, ref, 1e-6) << a << " " << hr << " " << d;
      }
    }
  }
}

TEST(CoverageExtremes, PolygonsAtAllScales) {
  // Convex polygons around the cone at every spread and distance, on tilted planes.
  testcfg::Rng rng(62);
  double worst = 0;
  for (double a : kSpreads) {
    const ConeFrame cone = make_cone(a, {-50, 20, 10}, normalize(Vec3{0.1, 0.9, 0.2}));
    const double T = a > 0 ? cone.tan_a : 1e-3;  // rays: polygons of size 1e-3 d
    for (double d : kDistances) {
      for (int k = 0; k < 20; ++k) {
        const std::vector<double> xy = testcfg::convex_outline(rng, rng.uniform(-1, 1), rng.uniform(-1, 1),
                                                               rng.log_uniform(0.1, 5), rng.integer(3, 7));
        const double tx = rng.uniform(-0.5, 0.5), ty = rng.uniform(-0.5, 0.5);
        std::vector<Vec3> v;
        for (size_t i = 0; i + 1 < xy.size(); i += 2) {
          // Where the vertex's ray meets the plane Z = d + tx X + ty Y, if in front.
          const double x = xy[i], y = xy[i + 1], den = 1 - T * (tx * x + ty * y);
          if (!(den > 0.05)) break;
          const double z = d / den;
          v.push_back(cone.apex + cone.frame.to_world({T * x * z, T * y * z, z}));
        }
        const int n = static_cast<int>(v.size());
        if (2 * static_cast<size_t>(n) != xy.size()) continue;
        for (CoverageMethod m : kMethods) expect_valid(coverage_polygon(cone, v.data(), n, m, true), "polygon");
        if (a > 0) {
          const double f = coverage_polygon(cone, v.data(), n, CoverageMethod::exact).fraction;
          const double ref = static_cast<double>(oracle::polygon(cone, v.data(), n).fraction);
          worst = std::fmax(worst, std::fabs(f - ref));
          EXPECT_NEAR(f, ref, 1e-6) << a << " " << d << " " << k;
        }
      }
    }
  }
  std::printf("polygons at all scales: max |exact - oracle| = %.2e\n", worst);
}

TEST(CoverageExtremes, DegeneratePolygons) {
  for (double a : {0.0, 1e-9, 1e-3, 0.5, 1.4}) {
    const ConeFrame cone = make_cone(a, {1, 1, 1}, normalize(Vec3{0, 0, 1}));
    const Vec3 o = cone.apex, w = cone.frame.w, u = cone.frame.u, v = cone.frame.v;
    const double s = std::fmax(std::tan(a), 1e-3);
    const std::vector<std::vector<Vec3>> zero_area = {
        {o + w, o + w, o + w},                                                        // one point three times
        {o + w - u * s, o + w, o + w + u * s},                                        // collinear through the axis
        {o + w - u * s, o + w + u * s, o + w - u * s, o + w + u * s},                 // back and forth
        {o + w * 1.0 - u * s, o + w * 2.0 - u * (2 * s), o + w * 3.0 - u * (3 * s)},  // on a line through the apex
        {o, o + w + u * s, o + w - u * s},                // edge-on: its plane contains the apex
        {o + u * s, o + w + u * s, o + w * 2.0 + u * s},  // edge-on, plane through the axis direction
    };
    for (const auto& poly : zero_area) {
      for (CoverageMethod m : kMethods) {
        const Coverage c = coverage_polygon(cone, poly.data(), static_cast<int>(poly.size()), m, true);
        expect_valid(c, "degenerate polygon");
        EXPECT_LE(c.fraction, 1e-12) << a;
      }
    }
    // Repeated vertices in an otherwise fine polygon do not change its coverage.
    const std::vector<Vec3> quad = {o + w - u * s - v * s, o + w + u * (0.5 * s) - v * s,
                                    o + w + u * (0.5 * s) + v * s, o + w - u * s + v * s};
    const std::vector<Vec3> quad_rep = {quad[0], quad[1], quad[1], quad[2], quad[3], quad[3], quad[0]};
    for (CoverageMethod m : kMethods) {
      const double f1 = coverage_polygon(cone, quad.data(), 4, m).fraction;
      const double f2 = coverage_polygon(cone, quad_rep.data(), 7, m).fraction;
      EXPECT_NEAR(f1, f2, 1e-12) << a;
    }
    // Fewer than three vertices, and a vertex exactly at the apex of an otherwise fine triangle.
    EXPECT_EQ(coverage_polygon(cone, quad.data(), 2, CoverageMethod::exact).fraction, 0.0);
    const std::vector<Vec3> at_apex = {o, o + w * 2.0 + u * s, o + w * 2.0 + v * s};
    for (CoverageMethod m : kMethods) expect_valid(coverage_polygon(cone, at_apex.data(), 3, m, true), "apex vertex");
  }
}

TEST(CoverageExtremes, RaysGiveBinaryCoverage) {
  const ConeFrame ray = make_cone(0, {0, 0, 0}, {0, 0, 1});
  const Vec3 tri[3] = {{-1, -1, 5}, {1, -1, 5}, {0, 1, 5}};
  EXPECT_EQ(coverage_polygon(ray, tri, 3, CoverageMethod::exact).fraction, 1.0);
  const Vec3 off[3] = {{1, -1, 5}, {2, -1, 5}, {1.5, 1, 5}};
  EXPECT_EQ(coverage_polygon(ray, off, 3, CoverageMethod::exact).fraction, 0.0);
  const Vec3 behind[3] = {{-1, -1, -5}, {1, -1, -5}, {0, 1, -5}};
  EXPECT_EQ(coverage_polygon(ray, behind, 3, CoverageMethod::exact).fraction, 0.0);
  EXPECT_EQ(coverage_sphere(ray, {0.5, 0, 5}, 1, CoverageMethod::exact).fraction, 1.0);
  EXPECT_EQ(coverage_sphere(ray, {1.5, 0, 5}, 1, CoverageMethod::exact).fraction, 0.0);
  EXPECT_EQ(coverage_sphere(ray, {0.5, 0, -5}, 1, CoverageMethod::exact).fraction, 0.0);
  EXPECT_EQ(coverage_plane(ray, {0, 0, 5}, normalize(Vec3{1, 0, 1}), CoverageMethod::exact).fraction, 1.0);
  EXPECT_EQ(coverage_plane(ray, {0, 0, -5}, normalize(Vec3{1, 0, 1}), CoverageMethod::exact).fraction, 0.0);
  EXPECT_EQ(coverage_plane(ray, {5, 0, 0}, {1, 0, 0}, CoverageMethod::exact).fraction, 0.0);  // parallel
  for (CoverageMethod m : kMethods) {
    const Coverage c = coverage_sphere(ray, {0.5, 0, 5}, 1, m, true);
    EXPECT_EQ(c.mask, kFullMask);
    EXPECT_EQ(c.cx, 0.0);
  }
}

}  // namespace
}  // namespace ct
