#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "shading/composite.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

ConeHit hit(uint32_t prim, double depth, double coverage, CoverageMask mask) {
  ConeHit h;
  h.prim = prim;
  h.depth = depth;
  h.coverage = coverage;
  h.mask = mask;
  return h;
}

TEST(HitList, KeepsTheKClosestInOrder) {
  HitList l(3);
  for (double d : {5.0, 1.0, 4.0, 2.0, 3.0}) l.insert(hit(static_cast<uint32_t>(d), d, 0.5, 1));
  ASSERT_EQ(l.size(), 3);
  EXPECT_EQ(l[0].depth, 1.0);
  EXPECT_EQ(l[1].depth, 2.0);
  EXPECT_EQ(l[2].depth, 3.0);
}

TEST(Composite, AbuttingHalvesLeakWithScalarButNotWithMasks) {
  // Two triangles sharing an edge through the cone's centre: half each, disjoint masks.
  const CoverageMask left = 0x00000000FFFFFFFFull, right = ~left;
  HitList l(8);
  l.insert(hit(0, 1.0, 0.5, left));
  l.insert(hit(1, 1.0 + 1e-9, 0.5, right));
  double w[kMaxHitList];
  EXPECT_NEAR(composite_weights(l, CompositeMethod::scalar, w), 0.75, 1e-12);  // the paper's leak
  EXPECT_NEAR(composite_weights(l, CompositeMethod::mask, w), 1.0, 1e-12);
}

TEST(Composite, OverlappingSurfacesHideWhatIsBehind) {
  HitList l(8);
  l.insert(hit(0, 1.0, 1.0, kFullMask));
  l.insert(hit(1, 2.0, 0.7, 0xFFFF));
  double w[kMaxHitList];
  EXPECT_NEAR(composite_weights(l, CompositeMethod::mask, w), 1.0, 1e-12);
  EXPECT_EQ(w[1], 0.0);
  EXPECT_NEAR(composite_weights(l, CompositeMethod::scalar, w), 1.0, 1e-12);
}

TEST(Composite, AlphaStaysInUnitRange) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 2000; ++trial) {
    HitList l(8);
    const int n = 1 + static_cast<int>(rng() % 8);
    for (int i = 0; i < n; ++i) l.insert(hit(i, u(rng), u(rng), rng()));
    double w[kMaxHitList];
    for (CompositeMethod m : {CompositeMethod::mask, CompositeMethod::scalar}) {
      const double a = composite_weights(l, m, w);
      EXPECT_GE(a, 0.0);
      EXPECT_LE(a, 1.0);
      for (int i = 0; i < l.size(); ++i) EXPECT_GE(w[i], 0.0);
    }
  }
}

TEST(BuildHitList, MergesCoplanarPiecesIndependentOfOrder) {
  Scene s = test::empty_scene(8);
  test::add_disk_fan(s, 1.0, 32);
  test::add_sphere(s, {0, 0, -5}, 1);
  s.finalize();
  std::vector<ConeHit> hits;
  for (uint32_t i = 0; i < 32; ++i) {
    ConeHit h = hit(s.spheres.size() + i, 10.0 + 1e-12 * i, 1.0 / 32, CoverageMask(3) << (2 * i));
    h.point = {0, 0, 0};
    h.normal = {0, 0, 1};
    hits.push_back(h);
  }
  ConeHit sphere = hit(0, 14.0, 1.0, kFullMask);
  hits.push_back(sphere);
  std::vector<ConeHit> shuffled = hits;
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937_64(11));
  HitList a(8), b(8);
  MergeCounts merges_a, merges_b;
  build_hit_list(s, hits, CompositeMethod::mask, true, &a, &merges_a);
  build_hit_list(s, shuffled, CompositeMethod::mask, true, &b, &merges_b);
  EXPECT_EQ(merges_a.coplanar, 31u);
  EXPECT_EQ(merges_b.coplanar, 31u);
  EXPECT_EQ(merges_a.surface, 0u);
  // The merged disk covers the whole cone: the sphere behind it can never show.
  ASSERT_EQ(a.size(), 1);
  ASSERT_EQ(b.size(), 1);
  EXPECT_NEAR(a[0].coverage, 1.0, 1e-12);
  EXPECT_EQ(a[0].mask, kFullMask);
  EXPECT_EQ(a[0].prim, b[0].prim);
  EXPECT_NEAR(a[0].coverage, b[0].coverage, 1e-15);
}

TEST(BuildHitList, KeepsWhatShowsThroughAPartialCover) {
  Scene s = test::empty_scene(8);
  test::add_disk_fan(s, 1.0, 32);
  test::add_sphere(s, {0, 0, -5}, 1);
  s.finalize();
  std::vector<ConeHit> hits;
  for (uint32_t i = 0; i < 31; ++i) {  // one piece of the disk missing
    ConeHit h = hit(s.spheres.size() + i, 10.0, 1.0 / 32, CoverageMask(3) << (2 * i));
    h.normal = {0, 0, 1};
    hits.push_back(h);
  }
  hits.push_back(hit(0, 14.0, 1.0, kFullMask));
  HitList l(8);
  build_hit_list(s, hits, CompositeMethod::mask, true, &l, nullptr);
  ASSERT_EQ(l.size(), 2);
  EXPECT_NEAR(l[0].coverage, 31.0 / 32, 1e-12);
  EXPECT_EQ(l[1].prim, 0u);
  double w[kMaxHitList];
  EXPECT_NEAR(composite_weights(l, CompositeMethod::mask, w), 1.0, 1e-12);
  EXPECT_NEAR(w[1], 1.0 / 32, 1e-12);  // the sphere shows through the missing piece
}

}  // namespace
}  // namespace ct
