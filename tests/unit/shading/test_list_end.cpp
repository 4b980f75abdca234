// ListEnd's rule (shading/list_end.h), case by case: a candidate beyond K standalone hits is
// skipped unless it could merge into a hit found so far: a coplanar piece of a plane group
// already hit, or a facet of a cylinder already hit. test_render_list_end checks the lists
// it leads to against testing every candidate.
#include <gtest/gtest.h>

#include <vector>

#include "core/plane_groups.h"
#include "core/scene_io/tessellate.h"
#include "shading/list_end.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

struct Prims {
  Scene scene;
  uint32_t sphere = 0;              // standalone
  uint32_t tile_a = 0, tile_b = 0;  // coplanar, one plane group
  uint32_t x1 = 0, x2 = 0;          // two facets of cylinder X
  uint32_t y1 = 0;                  // a facet of cylinder Y
};

Prims make_prims() {
  Prims p;
  Scene& s = p.scene;
  s = test::empty_scene(8);
  Material other = s.materials[0];
  other.name = "other";
  s.materials.push_back(other);
  test::add_sphere(s, {0, 0, 0}, 0.5);
  test::add_polygon(s, {{-2, -2, -3}, {0, -2, -3}, {0, 0, -3}});
  test::add_polygon(s, {{0, 0, -3}, {2, 0, -3}, {2, 2, -3}});
  ConeSpec x{{-1, 0, 1}, 0.3, {1, 0, 1}, 0.3};
  append_tessellated_cone(s, x, 7, 1, SourceLoc{});  // 7 facets: no two parallel
  ConeSpec y{{0, -1, 2}, 0.2, {0.3, 1, 2.5}, 0.2};
  append_tessellated_cone(s, y, 5, 0, SourceLoc{});
  s.finalize();
  auto polygon = [&](uint32_t i) { return static_cast<uint32_t>(s.spheres.size()) + i; };
  p.sphere = 0;
  p.tile_a = polygon(0);
  p.tile_b = polygon(1);
  p.x1 = polygon(2);
  p.x2 = polygon(3);
  p.y1 = polygon(2 + 7);
  return p;
}

ConeHit hit(uint32_t prim, double depth) {
  ConeHit h;
  h.prim = prim;
  h.depth = depth;
  return h;
}

TEST(ListEnd, TheScenesPrimitivesAreWhatTheCasesNeed) {
  const Prims p = make_prims();
  const Scene& s = p.scene;
  ASSERT_NE(plane_group_of(s, p.tile_a), kNoPlaneGroup);
  ASSERT_EQ(plane_group_of(s, p.tile_a), plane_group_of(s, p.tile_b));
  ASSERT_TRUE(may_merge(s, p.tile_a, p.tile_b));
  ASSERT_TRUE(same_surface(s, p.x1, p.x2));
  ASSERT_FALSE(same_surface(s, p.x1, p.y1));
  ASSERT_FALSE(may_merge(s, p.x1, p.x2)) << "facets of X must merge by surface only";
  EXPECT_TRUE(is_standalone(s, p.sphere, true));
  EXPECT_FALSE(is_standalone(s, p.tile_a, true));
  EXPECT_FALSE(is_standalone(s, p.x1, true));
}

TEST(ListEnd, SkipsOnlyBeyondKStandaloneHits) {
  const Prims p = make_prims();
  const Scene& s = p.scene;
  ListEnd le;
  MergeIndex mi;
  le.reset(2, true);
  mi.reset(true);
  std::vector<ConeHit> all;
  EXPECT_FALSE(le.skips(s, all, mi, p.sphere, 100)) << "an empty list ends nowhere";
  all.push_back(hit(p.sphere, 5));
  le.add(s, all.back());
  mi.add(s, all.back());
  EXPECT_FALSE(le.skips(s, all, mi, p.sphere, 100)) << "one of K = 2";
  // A facet's hit is not standalone: it does not fill the list.
  all.push_back(hit(p.x1, 1));
  le.add(s, all.back());
  mi.add(s, all.back());
  EXPECT_FALSE(le.skips(s, all, mi, p.sphere, 100));
  all.push_back(hit(p.sphere, 3));
  le.add(s, all.back());
  mi.add(s, all.back());
  EXPECT_FALSE(le.skips(s, all, mi, p.sphere, 4.9));
  EXPECT_FALSE(le.skips(s, all, mi, p.sphere, 5.0)) << "a candidate at the K-th depth may tie with it";
  EXPECT_TRUE(le.skips(s, all, mi, p.sphere, 5.1));
  // A nearer standalone hit moves the end forward; a farther one does not move it.
  le.add(s, hit(p.sphere, 7));
  EXPECT_FALSE(le.skips(s, all, mi, p.sphere, 4.9));
  le.add(s, hit(p.sphere, 4));
  EXPECT_TRUE(le.skips(s, all, mi, p.sphere, 4.5));
  EXPECT_FALSE(le.skips(s, all, mi, p.sphere, 3.9));
}

TEST(ListEnd, KeepsWhatMergesIntoAHitFoundSoFar) {
  const Prims p = make_prims();
  const Scene& s = p.scene;
  ListEnd le;
  MergeIndex mi;
  le.reset(1, true);
  mi.reset(true);
  std::vector<ConeHit> all{hit(p.sphere, 2)};
  le.add(s, all.back());
  mi.add(s, all.back());
  // Nothing of theirs found yet: their entries would start behind the end.
  EXPECT_TRUE(le.skips(s, all, mi, p.tile_b, 3));
  EXPECT_TRUE(le.skips(s, all, mi, p.x2, 3));
  // Found after that question (the keys are gathered lazily, then kept up to date).
  all.push_back(hit(p.tile_a, 2.5));
  le.add(s, all.back());
  mi.add(s, all.back());
  all.push_back(hit(p.x1, 2.6));
  le.add(s, all.back());
  mi.add(s, all.back());
  EXPECT_FALSE(le.skips(s, all, mi, p.tile_b, 3)) << "coplanar with a hit: may merge into it";
  EXPECT_FALSE(le.skips(s, all, mi, p.x2, 3)) << "a facet of a cylinder hit: may merge into its sheet";
  EXPECT_TRUE(le.skips(s, all, mi, p.y1, 3)) << "another cylinder";
  // Without surface merging, X's facets are standalone and never merge.
  ListEnd plain;
  MergeIndex pmi;
  plain.reset(1, false);
  pmi.reset(false);
  std::vector<ConeHit> some{hit(p.sphere, 2), hit(p.x1, 2.6)};
  for (const ConeHit& h : some) {
    plain.add(s, h);
    pmi.add(s, h);
  }
  EXPECT_TRUE(plain.skips(s, some, pmi, p.x2, 3));
  EXPECT_FALSE(plain.skips(s, some, pmi, p.x2, 1.9));
}

}  // namespace
}  // namespace ct
