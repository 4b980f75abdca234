// The surface merge of build_hit_list: the facets of one tessellated cylinder that face the
// apex the same way become one hit, with exactly their summed coverage, at a point on one
// of them; the other sheet and other cylinders stay separate.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <vector>

#include "core/cone_hit.h"
#include "core/plane_groups.h"
#include "core/tessellate.h"
#include "scene_builders.h"
#include "shading/composite.h"

namespace ct {
namespace {

void add_cylinder(Scene& s, Vec3 base, Vec3 apex, double r) {
  ConeSpec c;
  c.base = base;
  c.apex = apex;
  c.base_radius = r;
  c.apex_radius = r;
  append_tessellated_cone(s, c, 16, 0, SourceLoc{});
}

// Every hit of the cone, by brute force.
std::vector<ConeHit> all_hits(const Scene& s, const ConeFrame& f) {
  std::vector<ConeHit> hits;
  for (uint32_t p = 0; p < s.prim_count(); ++p) {
    ConeHit h;
    ConeCounters cc;
    if (cone_coverage(s, f, p, CoverageMethod::exact, &h, cc)) hits.push_back(h);
  }
  return hits;
}

ConeFrame cone_towards(Vec3 from, Vec3 at, double tan_spread) {
  Cone c;
  c.origin = from;
  c.dir = normalize(at - from);
  c.tan_spread = tan_spread;
  return ConeFrame::from(c);
}

double distance_to_plane(const Scene& s, uint32_t prim, Vec3 p) {
  const Polygon& poly = s.polygons[s.local_index(prim)];
  return std::fabs(dot(poly.normal, p - s.vertices[poly.first]));
}

TEST(SurfaceMerge, EachSheetOfACylinderIsOneHit) {
  Scene s = test::empty_scene(32);
  add_cylinder(s, {0, -3, 0}, {0, 3, 0}, 1.0);
  s.finalize();
  int cones = 0, merged_front = 0, filled_cones = 0, back_seen = 0;
  for (int i = 0; i <= 40; ++i) {
    // Cones of radius 0.45 at the cylinder, across it from one silhouette to the other:
    // each sees two to five facets of the front sheet and, near the silhouettes, some of
    // the back sheet's inner side through the gap.
    const ConeFrame f = cone_towards({0, 0, 10}, {-1.3 + 2.6 * i / 40, 0.1, 0}, 0.05);
    std::vector<ConeHit> hits = all_hits(s, f);
    double front = 0, back = 0;
    CoverageMask front_mask = 0;
    int front_count = 0, back_count = 0;
    const ConeHit* largest = nullptr;
    for (const ConeHit& h : hits) {
      (h.faces_apex ? front : back) += h.coverage;
      if (h.faces_apex) {
        front_mask |= h.mask;
        ++front_count;
        if (!largest || h.coverage > largest->coverage) largest = &h;
      } else {
        ++back_count;
      }
    }
    if (front_count == 0) continue;
    ++cones;
    const ConeHit largest_piece = *largest;
    std::vector<ConeHit> unmerged = hits;
    HitList merged_list(kMaxHitList), plain_list(kMaxHitList);
    MergeCounts merges, none;
    build_hit_list(s, hits, CompositeMethod::mask, true, &merged_list, &merges);
    build_hit_list(s, unmerged, CompositeMethod::mask, false, &plain_list, &none);
    EXPECT_EQ(none.surface, 0u);
    // Where the front sheet fills the cone, the list ends with it (hidden_after).
    const bool filled = front_mask == kFullMask;
    const int back_total = back_count;  // merged among themselves before the list ends
    if (filled) back_count = 0;
    EXPECT_EQ(plain_list.size(), front_count + back_count) << i;
    int front_hits = 0, back_hits = 0;
    for (int k = 0; k < merged_list.size(); ++k) {
      const ConeHit& h = merged_list[k];
      if (!h.faces_apex) {
        ++back_hits;
        continue;
      }
      ++front_hits;
      EXPECT_NEAR(h.coverage, std::min(front, 1.0), 1e-12) << i;
      EXPECT_EQ(h.mask, front_mask) << i;
      // The largest piece's own point: on the cylinder, not inside it.
      EXPECT_EQ(h.prim, largest_piece.prim) << i;
      EXPECT_EQ(h.depth, largest_piece.depth) << i;
      EXPECT_LT(distance_to_plane(s, h.prim, h.point), 1e-12) << i;
    }
    EXPECT_EQ(front_hits, 1) << i;
    EXPECT_EQ(back_hits, back_count > 0 ? 1 : 0) << i;
    EXPECT_EQ(merges.surface, static_cast<uint64_t>(front_count - 1 + std::max(back_total - 1, 0))) << i;
    merged_front += front_count > 1;
    filled_cones += filled;
    back_seen += back_hits;
  }
  EXPECT_EQ(cones, 41);
  EXPECT_GT(merged_front, 35);
  EXPECT_GT(filled_cones, 10);
  EXPECT_GT(back_seen, 10);
}

// A cylinder much thinner than the cone: its facets cover less than a mask sample, so the
// masks cannot tell the sheets apart. Only the facing rule keeps the back sheet, which
// lies behind the front one, from adding its coverage to it.
TEST(SurfaceMerge, SheetsOfAThinCylinderStaySeparate) {
  Scene s = test::empty_scene(32);
  add_cylinder(s, {0, -0.2, 0}, {0, 0.2, 0}, 0.001);
  s.finalize();
  const ConeFrame f = cone_towards({0, 0, 10}, {0.01, 0.02, 0}, 0.05);
  std::vector<ConeHit> hits = all_hits(s, f);
  double front = 0, back = 0;
  for (const ConeHit& h : hits) (h.faces_apex ? front : back) += h.coverage;
  ASSERT_GT(front, 0);
  ASSERT_GT(back, 0);
  HitList l(kMaxHitList);
  MergeCounts merges;
  build_hit_list(s, hits, CompositeMethod::mask, true, &l, &merges);
  ASSERT_EQ(l.size(), 2);
  EXPECT_NEAR(l[0].coverage + l[1].coverage, front + back, 1e-15);
  EXPECT_NEAR(l[0].faces_apex ? l[0].coverage : l[1].coverage, front, 1e-15);
  EXPECT_NE(l[0].faces_apex, l[1].faces_apex);
}

TEST(SurfaceMerge, TwoCylindersStayTwoHits) {
  Scene s = test::empty_scene(32);
  add_cylinder(s, {-0.5, -3, 0}, {-0.5, 3, 0}, 0.5);
  add_cylinder(s, {0.5, -3, 0}, {0.5, 3, 0}, 0.5);
  s.finalize();
  ASSERT_EQ(s.surfaces.size(), 2u);
  EXPECT_FALSE(same_surface(s, 0, 16));
  EXPECT_TRUE(same_surface(s, 0, 15));
  // Aimed at the line where they touch, the cone sees the front of both.
  const ConeFrame f = cone_towards({0, 0, 10}, {0, 0, 0}, 0.05);
  std::vector<ConeHit> hits = all_hits(s, f);
  HitList l(kMaxHitList);
  MergeCounts merges;
  build_hit_list(s, hits, CompositeMethod::mask, true, &l, &merges);
  int front[2] = {0, 0};
  for (int k = 0; k < l.size(); ++k)
    if (l[k].faces_apex) ++front[s.polygons[s.local_index(l[k].prim)].surface];
  EXPECT_EQ(front[0], 1);
  EXPECT_EQ(front[1], 1);
  EXPECT_GT(merges.surface, 0u);
}

TEST(SurfaceMerge, SurfaceBoundsHoldEveryFacet) {
  Scene s = test::empty_scene(32);
  add_cylinder(s, {1, -2, 0.5}, {-1, 3, 0.2}, 0.4);
  ConeSpec cone;
  cone.base = {2, 0, 0};
  cone.base_radius = 0.7;
  cone.apex = {2, 0, 2};
  append_tessellated_cone(s, cone, 7, 0, SourceLoc{});
  test::add_polygon(s, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  s.finalize();
  ASSERT_EQ(s.surfaces.size(), 2u);
  EXPECT_EQ(s.polygons.back().surface, kNoSurface);
  for (const Polygon& p : s.polygons) {
    if (p.surface == kNoSurface) continue;
    const Surface& sf = s.surfaces[p.surface];
    for (uint32_t i = 0; i < p.count; ++i)
      EXPECT_LE(length(s.vertices[p.first + i] - sf.bound_center), sf.bound_radius * (1 + 1e-12));
  }
}

}  // namespace
}  // namespace ct
