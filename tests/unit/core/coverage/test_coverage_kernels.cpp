// The kernels' building blocks, each against a reference computed another way in long
// double: spherical cap segments in every regime, unit-disk segments, the approx
// polynomials, lens centroids and the mask sample positions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/coverage/coverage.h"
#include "core/coverage/coverage_detail.h"
#include "tests/unit/core/coverage/coverage_oracle.h"
#include "tests/unit/core/coverage/test_coverage_configs.h"

namespace ct {
namespace {

using namespace coverage_detail;
using Real = long double;
constexpr Real kPiL = 3.141592653589793238462643383279502884L;

// 16-point Gauss-Legendre on [-1, 1] (positive nodes), long double, for composite rules.
constexpr Real kGx[8] = {0.98940093499164993851L, 0.94457502307323260027L, 0.86563120238783175520L,
                         0.75540440835500299865L, 0.61787624440264377057L, 0.45801677765722736968L,
                         0.28160355077925891543L, 0.09501250983763744051L};
constexpr Real kGw[8] = {0.02715245941175409641L, 0.06225352393864789363L, 0.09515851168249278569L,
                         0.12462897125553387689L, 0.14959598881657673597L, 0.16915651939500253587L,
                         0.18260341504492358378L, 0.18945061045506850217L};

template <class F>
Real composite_gauss(F f, Real a, Real b, int panels) {
  Real sum = 0;
  const Real h = (b - a) / panels;
  for (int p = 0; p < panels; ++p) {
    const Real c = a + (p + 0.5L) * h, r = 0.5L * h;
    for (int k = 0; k < 8; ++k) sum += kGw[k] * r * (f(c - r * kGx[k]) + f(c + r * kGx[k]));
  }
  return sum;
}

// S(t, psi) = 2t(1-t)/(1+t) * integral_0^psi 2 sin^2(s/2) / (1 + 2t cos s + t^2) ds: the
// integrand is positive and smooth for t <= 0.87, so a composite rule is exact to ~1e-19.
Real segment_reference(Real t, Real psi) {
  auto f = [t](Real s) {
    const Real h = std::sin(s / 2);
    return 2 * h * h / (1 + 2 * t * std::cos(s) + t * t);
  };
  return 2 * t * (1 - t) / (1 + t) * composite_gauss(f, 0, psi, 64);
}

TEST(CoverageKernels, CapSegmentIsAccurateInEveryRegime) {
  double worst = 0;
  for (double rho : {1e-9, 1e-6, 1e-3, 0.1, 0.5, 1.0, 1.4, 1.5}) {
    const double s = std::sin(0.5 * rho), versin = 2 * s * s;
    const double t = tan2_half_from_versin(versin);
    const Real cap = 4 * kPiL * t / (1 + t);
    for (double psi : {1e-9, 1e-6, 1e-3, 0.1, 1.0, 1.5, kPi / 2 - 1e-9, kPi / 2, kPi / 2 + 1e-9, 2.0, 3.0, kPi - 1e-9,
                       kPi, kPi + 1e-9, 4.0, 5.5, 2 * kPi - 1e-6, 2 * kPi - 1e-9}) {
      const Real ref = segment_reference(t, psi);
      const double got = cap_segment_solid_angle(t, psi);
      const double err = static_cast<double>(std::fabs(got - ref) / (ref + 1e-16L * cap));
      worst = std::fmax(worst, err);
      EXPECT_LE(err, 1e-13) << "rho=" << rho << " psi=" << psi << " got " << got << " ref "
                            << static_cast<double>(ref);
    }
  }
  std::printf("cap segment: max relative error %.2e\n", worst);
}

TEST(CoverageKernels, CapSegmentIsContinuousAcrossItsRegimes) {
  // Quadrature below psi = pi/2, closed form above, complement above pi.
  for (double t : {1e-18, 1e-6, 0.01, 0.3, 0.86}) {
    for (double psi0 : {kPi / 2, kPi}) {
      const double lo = cap_segment_solid_angle(t, psi0 * (1 - 1e-14));
      const double hi = cap_segment_solid_angle(t, psi0 * (1 + 1e-14));
      EXPECT_NEAR(hi / lo, 1.0, 1e-12) << t << " " << psi0;
    }
  }
}

TEST(CoverageKernels, UnitDiskSegment) {
  for (double delta : {-1.0, -0.999999999999, -0.7, -1e-9, 0.0, 1e-9, 0.3, 0.9, 0.999999, 0.999999999999, 1.0}) {
    const Real d = delta, s = std::sqrt((1 - d) * (1 + d));
    // Area of {x >= delta}, textbook form (long double; thin segments are checked below).
    const Real area = std::acos(d) - d * s;
    const DiskSegment seg = unit_disk_segment(delta);
    EXPECT_NEAR(seg.area, static_cast<double>(area), 1e-9 * static_cast<double>(s * s * s) + 1e-15) << delta;
    EXPECT_NEAR(seg.moment, static_cast<double>(2 * s * s * s / 3), 1e-15 * static_cast<double>(s * s * s)) << delta;
  }
  // Thin segments: relative precision, against the series (4 sqrt 2 / 3) h^1.5 (1 - 0.15 h),
  // h the height actually represented by the double 1 - h.
  for (double h0 : {1e-12, 1e-8, 1e-4}) {
    const double delta = 1 - h0;
    const Real h = 1 - Real(delta);
    const DiskSegment seg = unit_disk_segment(delta);
    const Real expect = 4 * std::sqrt(2.0L) / 3 * std::pow(h, 1.5L) * (1 - 0.15L * h);
    EXPECT_NEAR(seg.area / static_cast<double>(expect), 1.0, 1e-8) << h0;
  }
}

TEST(CoverageKernels, UMinusSinU) {
  for (double u : {1e-12, 1e-6, 1e-3, 0.1, 0.5, 0.999, 1.0, 2.0, 3.14}) {
    Real ref = 0, term = Real(u) * u * u / 6;
    for (int k = 1; k < 40; ++k) ref += term, term *= -Real(u) * u / ((2 * k + 2) * (2 * k + 3));
    EXPECT_NEAR(u_minus_sin_u(u) / static_cast<double>(ref), 1.0, 4e-16) << u;
  }
}

TEST(CoverageKernels, ApproxHalfplanePolynomial) {
  double worst = 0, prev = -1;
  for (int i = 0; i <= 100000; ++i) {
    const double u = i / 100000.0, x = 2 * u - 1;
    const double exact = 0.5 + (x * std::sqrt(std::fmax(0.0, 1 - x * x)) + std::asin(x)) / kPi;
    const double f = approx_halfplane_fraction(u);
    worst = std::fmax(worst, std::fabs(f - exact));
    EXPECT_GE(f, prev) << "not monotone at u=" << u;
    prev = f;
    if (u > 0 && u < 0.5) {  // relative, near the ends too
      EXPECT_LE(std::fabs(f - exact) / exact, 1.6e-3) << u;
    }
  }
  std::printf("approx circle/half-plane polynomial: max error %.2e\n", worst);
  EXPECT_LE(worst, 2.6e-5);
  EXPECT_EQ(approx_halfplane_fraction(0.0), 0.0);
  EXPECT_EQ(approx_halfplane_fraction(1.0), 1.0);
  EXPECT_NEAR(approx_halfplane_fraction(0.5), 0.5, 1e-15);
}

TEST(CoverageKernels, ApproxAtan2) {
  double worst = 0;
  for (int i = 0; i < 100000; ++i) {
    const double phi = -kPi + 2 * kPi * (i + 0.5) / 100000;
    for (double r : {1e-300, 1.0, 1e300}) {
      const double y = r * std::sin(phi), x = r * std::cos(phi);
      worst = std::fmax(worst, std::fabs(approx_atan2(y, x) - std::atan2(y, x)));
    }
  }
  std::printf("approx atan2: max error %.2e rad\n", worst);
  EXPECT_LE(worst, 2e-6);
  EXPECT_EQ(approx_atan2(0.0, 1.0), 0.0);
  EXPECT_NEAR(approx_atan2(1.0, 0.0), kPi / 2, 1e-15);
  EXPECT_NEAR(approx_atan2(0.0, -1.0), kPi, 1e-15);
}

TEST(CoverageKernels, ApproxLensAgainstThePlanarFormula) {
  testcfg::Rng rng(3);
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const double r2 = rng.log_uniform(1e-3, 1e4);
    const double gap = rng.uniform(-1.2, 1.2) * std::fmin(1.0, r2) + (rng.chance(0.5) ? 0 : rng.uniform(-1, 1));
    const double dist = gap + r2;
    if (dist < 0) continue;
    const double ref = static_cast<double>(oracle::planar_lens_fraction(1, r2, dist, gap));
    const double got = approx_lens_fraction(dist, r2, gap);
    worst = std::fmax(worst, std::fabs(got - ref));
  }
  std::printf("approx circle/circle: max error %.2e\n", worst);
  EXPECT_LE(worst, 2e-4);
}

TEST(CoverageKernels, LensCentroidMatchesNumericalMoments) {
  testcfg::Rng rng(4);
  for (int i = 0; i < 200; ++i) {
    const double lo = rng.uniform(-1.5, 0.9), hi = lo + rng.log_uniform(0.05, 100);
    if (hi <= -1) continue;
    const double r2 = 0.5 * (hi - lo), c2 = 0.5 * (hi + lo);
    // Moments over the lens by a polar grid of the unit disk.
    Real area = 0, mom = 0;
    const int n = 800;
    for (int a = 0; a < n; ++a) {
      const Real x = -1 + (a + 0.5L) * 2 / n;
      const Real half = std::sqrt(1 - x * x);
      for (int b = 0; b < n; ++b) {
        const Real y = -half + (b + 0.5L) * 2 * half / n;
        if ((x - c2) * (x - c2) + y * y <= Real(r2) * r2) area += 2 * half / n, mom += x * 2 * half / n;
      }
    }
    if (area < 1e-3) continue;
    EXPECT_NEAR(unit_disk_lens_centroid(lo, hi), static_cast<double>(mom / area), 5e-3) << lo << " " << hi;
  }
}

TEST(CoverageKernels, MaskSamplesHaveEqualSolidAngleCells) {
  for (double a : {1e-9, 1e-5, 1.1e-4, 0.01, 0.5, 1.4}) {
    const ConeFrame cone = testcfg::make_cone(a, {0, 0, 0}, {0, 0, 1});
    const Real versin_a = 2 * std::pow(std::sin(std::atan(Real(cone.tan_a)) / 2), 2);
    const Real golden = kPiL * (3 - std::sqrt(5.0L));
    for (int i = 0; i < kMaskSamples; ++i) {
      const TangentPoint p = coverage_mask_sample(cone, i);
      const Real r = std::sqrt(Real(p.x) * p.x + Real(p.y) * p.y);
      const Real theta = std::atan(r * cone.tan_a);
      const Real versin = 2 * std::pow(std::sin(theta / 2), 2);
      // Thin cones use the planar table: O(a^2) from the true radius, < 1e-8 here.
      EXPECT_NEAR(static_cast<double>(versin / versin_a), (i + 0.5) / kMaskSamples, 2e-8) << a << " " << i;
      Real dphi = std::remainder(std::atan2(Real(p.y), Real(p.x)) - golden * i, 2 * kPiL);
      EXPECT_NEAR(static_cast<double>(dphi), 0.0, 1e-12) << a << " " << i;
    }
  }
}

}  // namespace
}  // namespace ct
