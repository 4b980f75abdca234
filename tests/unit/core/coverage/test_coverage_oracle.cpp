// Checks of the oracle itself, before it judges the kernels: its quadrature rule, closed-form
// cases it must reproduce (computed here by formulas unrelated to both the oracle and the
// kernels), and agreement with stratified Monte Carlo.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "tests/unit/core/coverage/coverage_oracle.h"
#include "tests/unit/core/coverage/test_coverage_configs.h"

namespace ct {
namespace {

using oracle::Real;
using testcfg::make_cone;

TEST(CoverageOracle, GaussKronrodIsExactOnMonomials) {
  for (int k = 0; k <= 22; ++k) {
    Real kr, g;
    oracle::gauss_kronrod_monomial(k, kr, g);
    const Real exact = k % 2 ? 0 : Real(2) / (k + 1);
    EXPECT_NEAR(static_cast<double>(kr), static_cast<double>(exact), 1e-17) << "K15, x^" << k;
    if (k <= 13) {
      EXPECT_NEAR(static_cast<double>(g), static_cast<double>(exact), 1e-17) << "G7, x^" << k;
    }
  }
}

TEST(CoverageOracle, SphereOnTheAxisIsACapRatio) {
  // Silhouette centred on the axis: fraction = (1 - cos beta) / (1 - cos a) when beta < a.
  for (double a : {1e-6, 1e-3, 0.1, 0.7, 1.4}) {
    const ConeFrame cone = make_cone(a, {1, 2, 3}, normalize(Vec3{1, -1, 0.5}));
    for (double ratio : {0.1, 0.5, 0.99}) {
      const double beta = a * ratio, d = 7.0;
      const Vec3 c = cone.apex + cone.frame.w * d;
      const Real sa = std::sin(std::atan(Real(cone.tan_a)) / 2);
      // R = d sin(beta) was rounded to double: use the beta it represents.
      const Real R = static_cast<double>(d * std::sin(beta));
      const Real b = std::asin(R / d);
      const Real expect = (std::sin(b / 2) * std::sin(b / 2)) / (sa * sa);
      const oracle::Result r = oracle::sphere(cone, c, static_cast<double>(R));
      EXPECT_NEAR(static_cast<double>(r.fraction), static_cast<double>(expect), 1e-12) << a << " " << ratio;
    }
  }
}

TEST(CoverageOracle, PlaneThroughTheAxisCoversHalf) {
  for (double a : {1e-6, 0.01, 0.5, 1.4}) {
    const ConeFrame cone = make_cone(a, {0, 0, 0}, {0, 0, 1});
    const oracle::Result r = oracle::plane(cone, {0, 5, 0}, {0, 1, 0});
    EXPECT_NEAR(static_cast<double>(r.fraction), 0.5, 1e-13) << a;
  }
}

TEST(CoverageOracle, PolygonInsideTheConeMatchesGirard) {
  // A regular n-gon centred on the axis, inside the cone: its solid angle from Girard's
  // theorem (angle excess of the spherical polygon) divided by the cap.
  // (Girard's excess cancels against (n - 2) pi: thin cones would test double rounding.)
  for (double a : {0.05, 0.3, 1.2}) {
    const ConeFrame cone = make_cone(a, {0, 0, 0}, {0, 0, 1});
    for (int n : {3, 5, 8}) {
      const double r = 0.8 * std::tan(a);  // at depth 1
      std::vector<Vec3> v;
      for (int i = 0; i < n; ++i) v.push_back({r * std::cos(2 * M_PI * i / n), r * std::sin(2 * M_PI * i / n), 1});
      // Interior angle at each vertex of the spherical polygon: angle between the planes
      // (apex, v_i, v_{i-1}) and (apex, v_i, v_{i+1}).
      Real excess = 0;
      for (int i = 0; i < n; ++i) {
        const Vec3 p = v[(i + n - 1) % n], c = v[i], q = v[(i + 1) % n];
        const Vec3 n1 = normalize(cross(c, p)), n2 = normalize(cross(c, q));
        excess += std::acos(static_cast<Real>(dot(n1, n2)));
      }
      excess -= (n - 2) * Real(M_PI);
      const Real sa = std::sin(std::atan(Real(cone.tan_a)) / 2);
      const Real expect = excess / (4 * Real(M_PI) * sa * sa);
      const oracle::Result res = oracle::polygon(cone, v.data(), n);
      EXPECT_NEAR(static_cast<double>(res.fraction), static_cast<double>(expect), 1e-11) << a << " " << n;
    }
  }
}

TEST(CoverageOracle, AgreesWithStratifiedMonteCarlo) {
  testcfg::Rng rng(7);
  double worst = 0;
  for (int i = 0; i < 60; ++i) {
    const int shape = i % 3;
    double mc, ref;
    if (shape == 0) {
      const auto c = testcfg::random_sphere(rng, 1e-3, 1.4);
      ref = static_cast<double>(oracle::sphere(c.cone, c.center, c.radius).fraction);
      mc = oracle::monte_carlo(
          c.cone, [&](Real x, Real y) { return oracle::sphere_hit(c.cone, c.center, c.radius, x, y); }, 300, i);
    } else if (shape == 1) {
      const auto c = testcfg::random_plane(rng, 1e-3, 1.4);
      ref = static_cast<double>(oracle::plane(c.cone, c.point, c.normal).fraction);
      mc = oracle::monte_carlo(
          c.cone, [&](Real x, Real y) { return oracle::plane_hit(c.cone, c.point, c.normal, x, y); }, 300, i);
    } else {
      const auto c = testcfg::random_polygon(rng, 1e-3, 1.4);
      const int n = static_cast<int>(c.v.size());
      ref = static_cast<double>(oracle::polygon(c.cone, c.v.data(), n).fraction);
      mc = oracle::monte_carlo(
          c.cone, [&](Real x, Real y) { return oracle::polygon_hit(c.cone, c.v.data(), n, x, y); }, 300, i);
    }
    worst = std::fmax(worst, std::fabs(mc - ref));
    EXPECT_NEAR(mc, ref, 3e-3) << "config " << i;
  }
  std::printf("oracle vs stratified Monte Carlo (300x300): max |diff| = %.2e\n", worst);
}

// A second, unrelated integration for spheres: over the polar angle theta in [0, a], the
// azimuth range 2 Delta(theta) inside the silhouette from the haversine law,
// hav Delta = (hav beta - hav(theta - gamma)) / (sin theta sin gamma), by tanh-sinh per
// smooth piece. Catches features the azimuthal integrator could step over.
Real sphere_by_polar_angle(Real a, Real beta, Real gamma) {
  auto width = [&](Real th) {
    const Real den = std::sin(th) * std::sin(gamma);
    const Real num = std::sin((beta + th - gamma) / 2) * std::sin((beta - th + gamma) / 2);
    if (den <= 0) return num >= 0 ? 2 * Real(M_PI) : Real(0);
    const Real h = num / den;
    if (h <= 0) return Real(0);
    if (h >= 1) return 2 * Real(M_PI);
    return 4 * std::asin(std::sqrt(h));
  };
  std::vector<Real> br = {0, a};
  for (Real b : {std::fabs(gamma - beta), gamma + beta})
    if (b > 0 && b < a) br.push_back(b);
  std::sort(br.begin(), br.end());
  Real total = 0;
  for (size_t k = 0; k + 1 < br.size(); ++k) {
    const Real lo = br[k], hi = br[k + 1], h = 1.0L / 64;
    Real s = 0;
    for (int j = -64 * 6; j <= 64 * 6; ++j) {
      const Real t = j * h, u = std::tanh(Real(M_PI) / 2 * std::sinh(t));
      const Real ch = std::cosh(Real(M_PI) / 2 * std::sinh(t));
      const Real w = Real(M_PI) / 2 * std::cosh(t) / (ch * ch);
      const Real x = (lo + hi) / 2 + (hi - lo) / 2 * u;
      if (x <= lo || x >= hi) continue;
      s += w * width(x) * std::sin(x);
    }
    total += s * h * (hi - lo) / 2;
  }
  const Real sa = std::sin(a / 2);
  return total / (4 * Real(M_PI) * sa * sa);
}

TEST(CoverageOracle, SphereAgreesWithAPolarAngleIntegration) {
  testcfg::Rng rng(13);
  double worst = 0;
  for (int i = 0; i < 300; ++i) {
    const double a = rng.log_uniform(1e-6, 1.4);
    const double beta = std::fmin(1.45, a * std::pow(10.0, rng.uniform(-1.5, 1.5)));
    const double gamma = rng.uniform(std::fabs(a - beta), std::fmin(a + beta, M_PI));
    const ConeFrame cone = make_cone(a, {0, 0, 0}, {0, 0, 1});
    // Angles as the double inputs represent them.
    const Vec3 c{std::sin(gamma), 0, std::cos(gamma)};
    const double R = std::sin(beta);
    const Real d = std::sqrt(Real(c.x) * c.x + Real(c.z) * c.z);
    const Real b = std::asin(R / d), g = std::atan2(Real(c.x), Real(c.z)), al = std::atan(Real(cone.tan_a));
    const double ref = static_cast<double>(sphere_by_polar_angle(al, b, g));
    const double got = static_cast<double>(oracle::sphere(cone, c, R).fraction);
    worst = std::fmax(worst, std::fabs(got - ref));
    EXPECT_NEAR(got, ref, 1e-11) << i << " a=" << a << " beta=" << beta << " gamma=" << gamma;
  }
  std::printf("oracle vs polar-angle integration (spheres): max |diff| = %.2e\n", worst);
}

TEST(CoverageOracle, ReportsAConvergedErrorEstimate) {
  testcfg::Rng rng(11);
  Real worst = 0;
  int worst_intervals = 0;
  for (int i = 0; i < 300; ++i) {
    const auto s = testcfg::random_sphere(rng);
    const auto p = testcfg::random_polygon(rng);
    const oracle::Result a = oracle::sphere(s.cone, s.center, s.radius);
    const oracle::Result b = oracle::polygon(p.cone, p.v.data(), static_cast<int>(p.v.size()));
    worst = std::max({worst, a.error, b.error});
    worst_intervals = std::max({worst_intervals, a.intervals, b.intervals});
  }
  std::printf("oracle: max error estimate %.2Le, max intervals %d\n", worst, worst_intervals);
  EXPECT_LT(static_cast<double>(worst), 1e-11);
}

}  // namespace
}  // namespace ct
