// The surface merge of build_hit_list: the facets of one tessellated cylinder that face the
// apex the same way become one hit, with exactly their summed coverage, at a point on one
// of them; the other sheet and other cylinders stay separate.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "core/geometry/cone_hit.h"
#include "core/geometry/ray_intersect.h"
#include "core/geometry/surface_visibility.h"
#include "core/plane_groups.h"
#include "core/scene_io/tessellate.h"
#include "shading/composite.h"
#include "tests/unit/scene_builders.h"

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
    Vec3 blended;
    for (const ConeHit& h : hits) {
      (h.faces_apex ? front : back) += h.coverage;
      if (h.faces_apex) {
        blended = blended + h.normal * h.coverage;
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
      EXPECT_LT(length(h.normal - normalize(blended)), 1e-12) << i;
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
    const TessellatedSurface& sf = s.surfaces[p.surface];
    for (uint32_t i = 0; i < p.count; ++i)
      EXPECT_LE(length(s.vertices[p.first + i] - sf.bound_center), sf.bound_radius * (1 + 1e-12));
  }
}

// hidden_by_own_front against rays: wherever a ray inside the cone meets a facet the rule
// calls hidden, a nearer facet of the same cylinder must meet the ray first. Random
// cylinders and cones (pointed ends too), apexes beside them, beyond their ends (looking
// in) and far away, spreads from a hair to wide.
TEST(SurfaceVisibility, HiddenBackFacetsAreBehindTheirOwnFront) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1), u01(0, 1);
  int hidden = 0, looked_in = 0, checked_rays = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Scene s = test::empty_scene(8);
    ConeSpec c;
    c.base = {u(rng), u(rng), u(rng)};
    c.apex = c.base + normalize(Vec3{u(rng), u(rng), u(rng)}) * (0.2 + 2 * u01(rng));
    c.base_radius = 0.05 + u01(rng);
    c.apex_radius = trial % 4 == 0 ? 0.0 : 0.05 + u01(rng);
    append_tessellated_cone(s, c, 5 + trial % 12, 0, SourceLoc{});
    s.finalize();
    const Vec3 mid = (c.base + c.apex) * 0.5;
    // Apexes: along the axis beyond either end (looking in), or anywhere around.
    Vec3 eye;
    const Vec3 axis = normalize(c.apex - c.base);
    if (trial % 3 == 0)
      eye = (trial % 2 ? c.apex : c.base) + axis * ((trial % 2 ? 1 : -1) * (0.5 + 3 * u01(rng))) +
            Vec3{u(rng), u(rng), u(rng)} * 0.3;
    else
      eye = mid + normalize(Vec3{u(rng), u(rng), u(rng)}) * (1.5 + 20 * u01(rng));
    for (int k = 0; k < 20; ++k) {
      const double tan_a = std::exp(std::log(1e-4) + std::log(1e4) * u01(rng)) * 0.3;
      const Vec3 aim = mid + Vec3{u(rng), u(rng), u(rng)} * 0.8;
      const ConeFrame f = cone_towards(eye, aim, tan_a);
      for (uint32_t b = 0; b < s.prim_count(); ++b) {
        if (!hidden_by_own_front(s, f, b)) continue;
        ++hidden;
        for (int r = 0; r < 64; ++r) {
          // A direction inside the cone (uniform over its cross-section).
          const double rad = tan_a * std::sqrt(u01(rng)) * (1 - 1e-9), phi = 6.283185307179586 * u01(rng);
          Ray ray{f.apex, normalize(f.frame.to_world({rad * std::cos(phi), rad * std::sin(phi), 1.0})), 0, INFINITY};
          RayHit hb;
          if (!intersect_primitive(s, b, ray, &hb)) continue;
          ++checked_rays;
          bool front_first = false;
          for (uint32_t q = 0; q < s.prim_count() && !front_first; ++q) {
            RayHit hq;
            front_first = q != b && intersect_primitive(s, q, ray, &hq) && hq.t < hb.t;
          }
          ASSERT_TRUE(front_first) << "trial " << trial << " facet " << b;
        }
      }
      // Where the rule must not hide: some ray of the cone meets a back facet directly.
      for (int r = 0; r < 16; ++r) {
        const double rad = tan_a * std::sqrt(u01(rng)) * (1 - 1e-9), phi = 6.283185307179586 * u01(rng);
        Ray ray{f.apex, normalize(f.frame.to_world({rad * std::cos(phi), rad * std::sin(phi), 1.0})), 0, INFINITY};
        RayHit best;
        uint32_t first = UINT32_MAX;
        for (uint32_t q = 0; q < s.prim_count(); ++q) {
          RayHit hq;
          if (intersect_primitive(s, q, ray, &hq) && (first == UINT32_MAX || hq.t < best.t)) best = hq, first = q;
        }
        if (first == UINT32_MAX) continue;
        const Polygon& p = s.polygons[s.local_index(first)];
        if (dot(p.normal, ray.dir) > 0) {  // seen from behind: through an open end
          ++looked_in;
          EXPECT_FALSE(hidden_by_own_front(s, f, first)) << "trial " << trial;
        }
      }
    }
  }
  std::printf("hidden_by_own_front: %d hidden facets, %d rays checked, %d rays seeing a back facet\n", hidden,
              checked_rays, looked_in);
  EXPECT_GT(hidden, 5000);
  EXPECT_GT(checked_rays, 20000);
  EXPECT_GT(looked_in, 200);
}

}  // namespace
}  // namespace ct
