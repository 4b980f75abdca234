// Throughput of the coverage kernels, exact vs approx, and of the quick in/out tests.
//
// Each benchmark runs over a fixed pseudo-random set of 4096 configurations (seeded, so runs
// compare): cones with spreads log-uniform in [1e-4, 0.3] rad (primary cones to broad shadow
// cones), shapes placed so that the exact coverage is partial (0 < f < 1), or separately
// wholly in or out (f = 0 or 1, where the kernels exit early). Items/s = configurations/s.
// With one_spread:1 every cone has the spread of a 512-pixel image's primary cones (1.5e-3
// rad), as in a render, where the mask sample positions come from the per-thread cache;
// otherwise every configuration's cone has its own spread and its masks recompute them.
//   ./build/bin/bench_coverage --benchmark_min_time=0.5 --benchmark_repetitions=3
//       --benchmark_report_aggregates_only=true   (one command line)
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/coverage/coverage.h"

namespace {

using namespace ct;

constexpr int kConfigs = 4096;

class Rng {
 public:
  explicit Rng(uint64_t seed) : gen_(seed) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(gen_); }
  double log_uniform(double a, double b) { return std::exp(uniform(std::log(a), std::log(b))); }
  Vec3 unit() {
    const double z = uniform(-1, 1), p = uniform(0, 2 * M_PI), r = std::sqrt(1 - z * z);
    return {r * std::cos(p), r * std::sin(p), z};
  }

 private:
  std::mt19937_64 gen_;
};

constexpr double kPrimarySpread = 1.5e-3;

ConeFrame random_cone(Rng& rng, bool one_spread) {
  Cone c;
  c.origin = {rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-10, 10)};
  c.dir = rng.unit();
  const double a = rng.log_uniform(1e-4, 0.3);  // drawn either way: the same shapes follow
  c.tan_spread = std::tan(one_spread ? kPrimarySpread : a);
  return ConeFrame::from(c);
}

Vec3 direction(const ConeFrame& cone, double theta, double phi) {
  return cone.frame.to_world({std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)});
}

enum class Kind { partial, in_or_out };

bool wanted(double f, Kind kind) { return kind == Kind::partial ? (f > 0 && f < 1) : (f == 0 || f == 1); }

struct SphereConfig {
  ConeFrame cone;
  Vec3 center;
  double radius;
};

const std::vector<SphereConfig>& spheres(Kind kind, bool one_spread = false) {
  static std::vector<SphereConfig> sets[2][2];
  std::vector<SphereConfig>& set = sets[static_cast<int>(kind)][one_spread];
  if (!set.empty()) return set;
  Rng rng(1);
  while (set.size() < kConfigs) {
    SphereConfig s{random_cone(rng, one_spread), {}, 0};
    const double a = s.cone.half_angle, beta = std::fmin(1.4, a * rng.log_uniform(0.1, 10));
    const double gamma = kind == Kind::partial ? rng.uniform(std::fabs(a - beta), a + beta)
                                               : rng.uniform(0, 2 * (a + beta));
    const double d = rng.log_uniform(1, 1e3);
    s.center = s.cone.apex + direction(s.cone, gamma, rng.uniform(0, 6.28)) * d;
    s.radius = d * std::sin(beta);
    if (wanted(coverage_sphere(s.cone, s.center, s.radius, CoverageMethod::exact).fraction, kind)) set.push_back(s);
  }
  return set;
}

struct PlaneConfig {
  ConeFrame cone;
  Vec3 point, normal;
};

const std::vector<PlaneConfig>& planes(Kind kind, bool one_spread = false) {
  static std::vector<PlaneConfig> sets[2][2];
  std::vector<PlaneConfig>& set = sets[static_cast<int>(kind)][one_spread];
  if (!set.empty()) return set;
  Rng rng(2);
  while (set.size() < kConfigs) {
    PlaneConfig p{random_cone(rng, one_spread), {}, {}};
    const double a = p.cone.half_angle, h = kind == Kind::partial ? rng.uniform(-a, a) : rng.uniform(-3 * a, 3 * a);
    const double phi = rng.uniform(0, 6.28);
    const Vec3 m = p.cone.frame.to_world({std::cos(h) * std::cos(phi), std::cos(h) * std::sin(phi), std::sin(h)});
    p.point = p.cone.apex + m * rng.log_uniform(1, 1e3);
    p.normal = m;
    if (wanted(coverage_plane(p.cone, p.point, p.normal, CoverageMethod::exact).fraction, kind)) set.push_back(p);
  }
  return set;
}

struct TriangleConfig {
  ConeFrame cone;
  Vec3 v[3];
  Vec3 bound_center, normal;
  double bound_radius;
};

// Triangles of 0.3 to 3 cone radii near the axis, on planes tilted up to 60 degrees.
const std::vector<TriangleConfig>& triangles(Kind kind, bool one_spread = false) {
  static std::vector<TriangleConfig> sets[2][2];
  std::vector<TriangleConfig>& set = sets[static_cast<int>(kind)][one_spread];
  if (!set.empty()) return set;
  Rng rng(3);
  while (set.size() < kConfigs) {
    TriangleConfig t{random_cone(rng, one_spread), {}, {}, {}, 0};
    const double T = t.cone.tan_a, depth = rng.log_uniform(1, 1e3), size = rng.log_uniform(0.3, 3);
    const double cx = rng.uniform(-1.5, 1.5), cy = rng.uniform(-1.5, 1.5);
    const double tilt = rng.uniform(0, 1.05), az = rng.uniform(0, 6.28);
    const Vec3 n{std::sin(tilt) * std::cos(az), std::sin(tilt) * std::sin(az), std::cos(tilt)};
    bool ok = true;
    for (Vec3& v : t.v) {
      const Vec3 dir{T * (cx + size * rng.uniform(-1, 1)), T * (cy + size * rng.uniform(-1, 1)), 1};
      const double nd = dot(n, dir);
      ok = ok && nd > 0;
      v = t.cone.apex + t.cone.frame.to_world(dir * (depth * n.z / nd));
    }
    if (!ok) continue;
    t.bound_center = (t.v[0] + t.v[1] + t.v[2]) / 3.0;
    for (const Vec3& v : t.v) t.bound_radius = std::fmax(t.bound_radius, length(v - t.bound_center));
    t.normal = normalize(cross(t.v[1] - t.v[0], t.v[2] - t.v[0]));
    if (wanted(coverage_polygon(t.cone, t.v, 3, CoverageMethod::exact).fraction, kind)) set.push_back(t);
  }
  return set;
}

template <class Set, class F>
void run(benchmark::State& state, const Set& set, F f) {
  double sink = 0;
  for (auto _ : state) {
    for (const auto& c : set) sink += f(c);
    benchmark::DoNotOptimize(sink);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(set.size()));
}

CoverageMethod method_of(const benchmark::State& state) {
  return state.range(0) == 0 ? CoverageMethod::exact : CoverageMethod::approx;
}
Kind kind_of(const benchmark::State& state) { return state.range(1) == 0 ? Kind::partial : Kind::in_or_out; }
bool one_spread_of(const benchmark::State& state) { return state.range(3) != 0; }

void BM_Sphere(benchmark::State& state) {
  const CoverageMethod m = method_of(state);
  const bool mask = state.range(2) != 0;
  run(state, spheres(kind_of(state), one_spread_of(state)), [&](const SphereConfig& c) {
    const Coverage cov = coverage_sphere(c.cone, c.center, c.radius, m, mask);
    return cov.fraction + static_cast<double>(cov.mask & 1);
  });
}

void BM_Plane(benchmark::State& state) {
  const CoverageMethod m = method_of(state);
  const bool mask = state.range(2) != 0;
  run(state, planes(kind_of(state), one_spread_of(state)), [&](const PlaneConfig& c) {
    const Coverage cov = coverage_plane(c.cone, c.point, c.normal, m, mask);
    return cov.fraction + static_cast<double>(cov.mask & 1);
  });
}

void BM_Triangle(benchmark::State& state) {
  const CoverageMethod m = method_of(state);
  const bool mask = state.range(2) != 0;
  run(state, triangles(kind_of(state), one_spread_of(state)), [&](const TriangleConfig& c) {
    const Coverage cov = coverage_polygon(c.cone, c.v, 3, m, mask);
    return cov.fraction + static_cast<double>(cov.mask & 1);
  });
}

Kind inout_kind_of(const benchmark::State& state) { return state.range(0) == 0 ? Kind::partial : Kind::in_or_out; }

void BM_InoutSphere(benchmark::State& state) {
  run(state, spheres(inout_kind_of(state)),
      [](const SphereConfig& c) { return inout_sphere(c.cone, c.center, c.radius) ? 1.0 : 0.0; });
}
void BM_InoutPlane(benchmark::State& state) {
  run(state, planes(inout_kind_of(state)),
      [](const PlaneConfig& c) { return inout_plane(c.cone, c.point, c.normal) ? 1.0 : 0.0; });
}
void BM_InoutTriangle(benchmark::State& state) {
  run(state, triangles(inout_kind_of(state)), [](const TriangleConfig& c) {
    return inout_polygon(c.cone, c.bound_center, c.bound_radius, c.v[0], c.normal) ? 1.0 : 0.0;
  });
}

// Args: {method (0 exact, 1 approx), set (0 partial, 1 in-or-out), mask (0, 1), one spread
// (0, 1)}.
void coverage_args(benchmark::internal::Benchmark* b) {
  b->ArgNames({"approx", "in_or_out", "mask", "one_spread"});
  for (int kind : {0, 1})
    for (int method : {0, 1}) b->Args({method, kind, 0, 0});
  b->Args({0, 0, 1, 0});
  b->Args({1, 0, 1, 0});
  b->Args({0, 0, 0, 1});
  b->Args({0, 0, 1, 1});
}

}  // namespace

BENCHMARK(BM_Sphere)->Apply(coverage_args);
BENCHMARK(BM_Plane)->Apply(coverage_args);
BENCHMARK(BM_Triangle)->Apply(coverage_args);
BENCHMARK(BM_InoutSphere)->ArgName("in_or_out")->Arg(0)->Arg(1);
BENCHMARK(BM_InoutPlane)->ArgName("in_or_out")->Arg(0)->Arg(1);
BENCHMARK(BM_InoutTriangle)->ArgName("in_or_out")->Arg(0)->Arg(1);

BENCHMARK_MAIN();
