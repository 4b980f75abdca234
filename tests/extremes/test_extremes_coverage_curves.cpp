// Coverage error against the long-double oracle as curves over the spread (1e-9 .. 1.4 rad)
// and the distance (1e-4 .. 1e7), per primitive kind and method. Each point is the worst of
// a few fixed partial overlaps scaled with the spread and the distance (the geometry in
// units of the cone's radius at that distance), so that a curve shows what the kernel
// loses to the magnitudes alone. Printed as "extremes-curve KIND METHOD a d error" lines
// (tools/bench/extremes.py plots them); asserted against bounds a little above what was
// measured, and every answer finite and in [0, 1].
#include <gtest/gtest.h>

#include <algorithm>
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
using testcfg::tangent_point_at_depth;

const double kSpreads[] = {1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 0.1, 0.4, 0.7, 1.0, 1.2, 1.4};
const double kDistances[] = {1e-4, 1e-3, 1e-2, 0.1, 1, 10, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7};

// A cone of spread a whose apex lies at a distance-scaled offset from the origin (so that
// the coordinates carry the distance's magnitude, as a scene's would) along a fixed axis.
ConeFrame cone_at(double a, double d) {
  return make_cone(a, Vec3{0.3, -0.2, 0.1} * d, normalize(Vec3{0.3, -0.2, 0.9}));
}

// The worst |kernel - oracle| of each method over a few configurations.
struct Errors {
  double exact = 0, approx = 0;
  // One configuration: `kernel(method)` gives the kernel's fraction, `oracle` the oracle's.
  // Every answer must be finite and in [0, 1].
  template <class Kernel>
  void add(const Kernel& kernel, double oracle, const char* what, double a, double d) {
    for (CoverageMethod m : {CoverageMethod::exact, CoverageMethod::approx}) {
      const double f = kernel(m);
      EXPECT_TRUE(std::isfinite(f) && f >= 0 && f <= 1) << what << " a " << a << " d " << d << " " << f;
      double& worst = m == CoverageMethod::exact ? exact : approx;
      worst = std::max(worst, std::fabs(f - oracle));
    }
  }
};

Errors sphere_errors(double a, double d) {
  const ConeFrame cone = cone_at(a, d);
  Errors e;
  // (silhouette radius, centre's angle from the axis) in units of the spread: a sphere
  // across the cone's edge, one inside it, and one larger than the cone.
  for (auto [beta_k, gamma_k] : {std::pair{0.6, 1.0}, {0.3, 0.5}, {1.5, 1.2}}) {
    const double beta = std::min(beta_k * a, 1.5), gamma = std::min(gamma_k * a, M_PI / 2);
    const Vec3 c = cone.apex + frame_direction(cone, gamma, 0.7) * d;
    const double r = d * std::sin(beta);
    const double ref = static_cast<double>(oracle::sphere(cone, c, r).fraction);
    e.add([&](CoverageMethod m) { return coverage_sphere(cone, c, r, m).fraction; }, ref, "sphere", a, d);
  }
  return e;
}

Errors plane_errors(double a, double d) {
  const ConeFrame cone = cone_at(a, d);
  Errors e;
  // The horizon at these fractions of the spread from the axis, the plane d from the apex.
  for (double hr : {-0.7, 0.3, 0.9}) {
    const double h = hr * a;
    const Vec3 m = cone.frame.to_world({std::cos(h), 0, std::sin(h)});
    const Vec3 p = cone.apex + m * d;
    const double ref = static_cast<double>(oracle::plane(cone, p, m).fraction);
    e.add([&](CoverageMethod meth) { return coverage_plane(cone, p, m, meth).fraction; }, ref, "plane", a, d);
  }
  return e;
}

Errors polygon_errors(double a, double d) {
  const ConeFrame cone = cone_at(a, d);
  Errors e;
  // In units of the cone's radius at depth d: a triangle with an edge 0.3 radii from the
  // axis, facing the cone, and a tilted one (its vertices at different depths) across it.
  const std::vector<std::vector<Vec3>> tris = {
      {tangent_point_at_depth(cone, -3, 0.3, d), tangent_point_at_depth(cone, 3, 0.3, d),
       tangent_point_at_depth(cone, 0, 5, d)},
      {tangent_point_at_depth(cone, -2, -0.5, d), tangent_point_at_depth(cone, 2.5, 0.2, 1.5 * d),
       tangent_point_at_depth(cone, 0.1, 3, 0.7 * d)}};
  for (const auto& t : tris) {
    const double ref = static_cast<double>(oracle::polygon(cone, t.data(), 3).fraction);
    e.add([&](CoverageMethod m) { return coverage_polygon(cone, t.data(), 3, m).fraction; }, ref, "polygon", a, d);
  }
  return e;
}

// The bounds, a few times what was measured at each spread: the exact kernels lose about
// 2e-17 / a (a coordinate's rounding over the spread: 2.3e-8 at a = 1e-9, 3e-15 at 0.01);
// approx, the paper's planar model, is off by up to 7e-5 for thin cones and ~0.07 a^2 for
// wide ones (0.14 at 1.4, the sphere).
double exact_bound(double a) { return 1e-14 + 1e-16 / a; }
double approx_bound(double a) { return 1e-4 + 0.1 * a * a; }

struct Kind {
  const char* name;
  Errors (*errors)(double a, double d);
};

TEST(CoverageCurves, ErrorAgainstTheOracleOverSpreadAndDistance) {
  const Kind kinds[] = {{"sphere", sphere_errors}, {"plane", plane_errors}, {"polygon", polygon_errors}};
  for (const Kind& k : kinds) {
    double worst_exact = 0, worst_approx = 0;
    for (double a : kSpreads)
      for (double d : kDistances) {
        const Errors e = k.errors(a, d);
        std::printf("extremes-curve %s exact %.3g %.3g %.6e\n", k.name, a, d, e.exact);
        std::printf("extremes-curve %s approx %.3g %.3g %.6e\n", k.name, a, d, e.approx);
        EXPECT_LE(e.exact, exact_bound(a)) << k.name << " a " << a << " d " << d;
        EXPECT_LE(e.approx, approx_bound(a)) << k.name << " a " << a << " d " << d;
        worst_exact = std::max(worst_exact, e.exact);
        worst_approx = std::max(worst_approx, e.approx);
      }
    std::printf("%s: worst |exact - oracle| %.3e, |approx - oracle| %.3e\n", k.name, worst_exact, worst_approx);
  }
}

TEST(CoverageCurves, TheErrorDoesNotGrowWithTheDistance) {
  // The geometry scales with the distance, so the exact kernel's answer must not depend on
  // it beyond rounding: at every spread the answers over 1e-4 .. 1e7 differ by no more
  // than the exact kernel's error bound.
  double worst = 0;
  for (double a : kSpreads) {
    double lo = 1, hi = 0;
    for (double d : kDistances) {
      const ConeFrame cone = cone_at(a, d);
      const Vec3 c = cone.apex + frame_direction(cone, a, 0.7) * d;
      const double f = coverage_sphere(cone, c, d * std::sin(std::min(0.6 * a, 1.5)), CoverageMethod::exact).fraction;
      lo = std::min(lo, f);
      hi = std::max(hi, f);
    }
    EXPECT_LE(hi - lo, exact_bound(a)) << "a " << a;
    worst = std::max(worst, (hi - lo) * a);
  }
  std::printf("answers over distances 1e-4 .. 1e7 differ by at most %.2e / a\n", worst);
}

}  // namespace
}  // namespace ct
