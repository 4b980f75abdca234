// Coverage masks: the full/empty rules, agreement of every bit with an independent 3D hit
// test at the published sample positions, popcount against the fraction, and crack-free
// masks for abutting triangles.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include "core/coverage/coverage.h"
#include "core/coverage/coverage_detail.h"
#include "tests/unit/core/coverage/coverage_oracle.h"
#include "tests/unit/core/coverage/test_coverage_configs.h"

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
    if (c.fraction > 0.2 && c.fraction < 0.8)
      worst_plane = std::fmax(worst_plane, std::fabs(popcount(c.mask) / 64.0 - c.fraction));
    const auto s = testcfg::random_sphere(rng, 1e-6, 1.4);
    const Coverage d = coverage_sphere(s.cone, s.center, s.radius, CoverageMethod::exact, true);
    if (d.fraction > 0.2 && d.fraction < 0.8)
      worst_sphere = std::fmax(worst_sphere, std::fabs(popcount(d.mask) / 64.0 - d.fraction));
  }
  std::printf("|popcount/64 - fraction| for fractions in (0.2, 0.8): planes %.3f, spheres %.3f\n", worst_plane,
              worst_sphere);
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

// The mask builders (two samples per instruction, edge by edge for polygons, with exact
// shortcuts) against the per-sample tests they replace, bit for bit.
// Runs `body` once on each path of the mask builders this CPU has: one lane, two (SSE2), and
// four (AVX2) where available; restores the default afterwards.
template <class Body>
void on_every_mask_path(Body&& body) {
  for (int lanes : {1, 2, 4}) {
    if (!coverage_detail::use_mask_lanes(lanes)) continue;  // not on this CPU
    SCOPED_TRACE(lanes == 4 ? "AVX2" : lanes == 2 ? "SSE2" : "one lane");
    body();
  }
  coverage_detail::use_mask_lanes(coverage_detail::widest_mask_lanes());
}

TEST(CoverageMask, BuildersEqualThePerSampleTests) {
  on_every_mask_path([] {
    using namespace coverage_detail;
    testcfg::Rng rng(45);
    int spheres = 0, planes = 0, polygons = 0;
    for (int i = 0; i < 6000; ++i) {
      const double a_min = i % 3 == 0 ? 1e-9 : 1e-6;
      const auto sc = testcfg::random_sphere(rng, a_min, 1.4);
      const SphereView sv = view_sphere(sc.cone, sc.center, sc.radius);
      if (!sv.apex_inside && sc.cone.tan_a > 0) {
        const SphereSampleTest t(sc.cone, sv);
        ASSERT_EQ(sphere_mask(sc.cone, t), build_mask(sc.cone, t)) << i;
        ++spheres;
      }
      const auto pc = testcfg::random_plane(rng, a_min, 1.4);
      const PlaneView pv = view_plane(pc.cone, pc.point, pc.normal);
      if (!pv.on_plane && pc.cone.tan_a > 0) {
        ASSERT_EQ(plane_mask(pc.cone, pv),
                  build_mask(pc.cone, [&](TangentPoint q) { return plane_contains(pc.cone, pv, q); }))
            << i;
        ++planes;
      }
      const auto gc = testcfg::random_polygon(rng, a_min, 1.4);
      ProjectedPolygon poly;
      project_polygon(gc.cone, gc.v.data(), static_cast<int>(gc.v.size()), poly);
      if (poly.size() >= 3) {
        ASSERT_EQ(polygon_mask(gc.cone, poly), build_mask(gc.cone, PolygonSampleTest(poly))) << i << " " << gc.kind;
        ++polygons;
      }
    }
    EXPECT_GT(spheres, 5000);
    EXPECT_GT(planes, 5000);
    EXPECT_GT(polygons, 3000);
  });
}

// The polygon builder's shortcuts (edges beyond the samples' bounding box: skipped, or only
// their straddle test) at and around their thresholds, and edges through samples.
TEST(CoverageMask, PolygonShortcutsAreExactAtTheirThresholds) {
  on_every_mask_path([] {
    using namespace coverage_detail;
    testcfg::Rng rng(46);
    int tested = 0, nonempty = 0;
    for (double a : {1e-9, 2e-4, 0.05, 0.3, 1.2}) {
      const ConeFrame cone = make_cone(a, {0, 0, 0}, {0, 0, 1});
      const MaskSampleSet& s = mask_sample_set(cone);
      const MaskSampleSet box = s;  // (the reference may be evicted below)
      for (int trial = 0; trial < 400; ++trial) {
        // A quadrilateral with one near-vertical side just beyond (or just inside) the box's
        // right or left side, or through a sample; the others far out or through the disk.
        const double offs[] = {0.0, 1e-16, -1e-16, 1e-14, -1e-14, 1e-12, -1e-12, 1e-11, 1e-9, -1e-9, 1e-3};
        const double off = offs[rng.integer(0, 10)] * (rng.chance(0.5) ? 1 : std::fabs(box.x_max) + 1);
        const int pick = rng.integer(0, 3);
        const int si = rng.integer(0, kMaskSamples - 1);
        double x_side = pick == 0 ? box.x_max + off : pick == 1 ? box.x_min - off : box.x[si] + off;
        const double tilt = rng.chance(0.5) ? 0.0 : rng.uniform(-1e-9, 1e-9);
        const double y0 = rng.uniform(-1.5, 0.5), y1 = rng.uniform(y0, 1.5);
        const double far = rng.chance(0.5) ? -1.2 : rng.uniform(-1.2, 1.2);
        const double far2 = pick == 1 ? -far : far;
        ProjectedPolygon poly;
        TangentPoint* p = poly.resize(4);
        const bool flip = rng.chance(0.5);
        p[0] = {x_side, y0};
        p[1] = {x_side + tilt, y1};
        p[2] = {far2, y1 + rng.uniform(-0.3, 0.3)};
        p[3] = {far2 * rng.uniform(0.5, 1.0), y0 + rng.uniform(-0.3, 0.3)};
        if (flip) std::swap(p[1], p[3]);
        const CoverageMask fast = polygon_mask(cone, poly), ref = build_mask(cone, PolygonSampleTest(poly));
        ASSERT_EQ(fast, ref) << a << " " << trial;
        ++tested;
        nonempty += ref != 0;
      }
    }
    EXPECT_EQ(tested, 2000);
    EXPECT_GT(nonempty, 500);
  });
}

// The cached positions (two samples at a time) equal the one-at-a-time reference bit for
// bit in every regime of the radius mapping and at its thresholds.
TEST(CoverageMask, SamplePositionsEqualTheScalarReference) {
  using namespace coverage_detail;
  std::vector<double> spreads = {1e-9, 9.9999e-5, 1e-4, 1.0001e-4, 1.5e-3, 0.01, 0.1, 0.2, 0.5, 1.0, 1.4, 1.5};
  for (double v : {1e-4, 0.02}) {  // the versine thresholds, and around them
    const double a = 2 * std::asin(std::sqrt(v / 2));
    for (double k : {1 - 1e-12, 1.0, 1 + 1e-12}) spreads.push_back(a * k);
  }
  testcfg::Rng rng(47);
  for (int i = 0; i < 300; ++i) spreads.push_back(rng.log_uniform(1e-5, 1.5));
  auto same = [](double a, double b) { return std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b); };
  for (double a : spreads) {
    const ConeFrame cone = make_cone(a, {0, 0, 0}, {0, 0, 1});
    MaskSampleSet ref;
    mask_sample_set_reference(cone, ref);
    const MaskSampleSet& got = mask_sample_set(cone);
    for (int k = 0; k < kMaskSamples; ++k) {
      ASSERT_TRUE(same(got.x[k], ref.x[k]) && same(got.y[k], ref.y[k]) && same(got.r2[k], ref.r2[k]))
          << a << " " << k;
      EXPECT_EQ(got.r2[k], got.x[k] * got.x[k] + got.y[k] * got.y[k]);
    }
    EXPECT_TRUE(same(got.x_min, ref.x_min) && same(got.x_max, ref.x_max) && same(got.y_min, ref.y_min) &&
                same(got.y_max, ref.y_max))
        << a;
  }
}

// The per-thread cache of sample positions returns exactly the positions of a fresh
// computation, across evictions (more spreads than entries) and threads.
TEST(CoverageMask, SamplePositionCacheIsExactAcrossEvictionsAndThreads) {
  using namespace coverage_detail;
  std::vector<ConeFrame> cones;
  for (double a : {1e-5, 1.5e-3, 1.5e-3 * (1 + 1e-15), 0.01, 0.1, 0.15, 0.3, 0.7, 1.4})
    cones.push_back(make_cone(a, {1, 2, 3}, normalize(Vec3{0.2, -0.3, 1})));
  ASSERT_GT(cones.size(), static_cast<size_t>(kMaskSampleCacheEntries));
  auto snapshot = [&] {
    std::vector<std::vector<TangentPoint>> out;
    for (const ConeFrame& c : cones) {
      std::vector<TangentPoint> v(kMaskSamples);
      mask_samples(c, v.data());
      out.push_back(v);
    }
    return out;
  };
  const auto first = snapshot();
  auto same = [&](const std::vector<std::vector<TangentPoint>>& got) {
    for (size_t c = 0; c < cones.size(); ++c)
      for (int i = 0; i < kMaskSamples; ++i)
        if (std::bit_cast<uint64_t>(got[c][i].x) != std::bit_cast<uint64_t>(first[c][i].x) ||
            std::bit_cast<uint64_t>(got[c][i].y) != std::bit_cast<uint64_t>(first[c][i].y))
          return false;
    return true;
  };
  // Neighbouring spreads differ: the key is the spread itself, not a rounding of it.
  EXPECT_NE(first[1][kMaskSamples - 1].x, first[2][kMaskSamples - 1].x);
  for (int round = 0; round < 5; ++round) EXPECT_TRUE(same(snapshot())) << round;
  // Interleaved hits and misses: one spread asked for repeatedly between the others.
  for (size_t c = 0; c < cones.size(); ++c) {
    TangentPoint q = coverage_mask_sample(cones[1], 7);
    EXPECT_EQ(q.x, first[1][7].x);
    q = coverage_mask_sample(cones[c], 63);
    EXPECT_EQ(q.x, first[c][63].x);
    EXPECT_EQ(q.y, first[c][63].y);
  }
  // A spread asked for between ever new ones stays cached (least recently used out): the
  // same entry, not a recomputation.
  const ConeFrame hot = make_cone(1.5e-3, {0, 0, 0}, {0, 0, 1});
  const MaskSampleSet* hot_set = &mask_sample_set(hot);
  for (int i = 0; i < 50; ++i) {
    mask_sample_set(make_cone(0.01 * (1 + i * 1e-3), {0, 0, 0}, {0, 0, 1}));
    if (i % 3 == 0) mask_sample_set(make_cone(0.2 * (1 + i * 1e-3), {0, 0, 0}, {0, 0, 1}));
    EXPECT_EQ(&mask_sample_set(hot), hot_set) << i;
  }
  bool other_thread_same = false;
  std::thread t([&] { other_thread_same = same(snapshot()); });
  t.join();
  EXPECT_TRUE(other_thread_same);
  // The bounding box is the samples'.
  for (const ConeFrame& c : cones) {
    const MaskSampleSet& s = mask_sample_set(c);
    double x_min = 1, x_max = -1, y_min = 1, y_max = -1;
    for (int i = 0; i < kMaskSamples; ++i)
      x_min = std::fmin(x_min, s.x[i]), x_max = std::fmax(x_max, s.x[i]), y_min = std::fmin(y_min, s.y[i]),
      y_max = std::fmax(y_max, s.y[i]);
    EXPECT_EQ(s.x_min, x_min);
    EXPECT_EQ(s.x_max, x_max);
    EXPECT_EQ(s.y_min, y_min);
    EXPECT_EQ(s.y_max, y_max);
  }
}

}  // namespace
}  // namespace ct
