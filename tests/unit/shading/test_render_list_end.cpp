// A cone skips the candidates that lie behind K standalone hits nearer than them (they
// cannot enter its hit list of K: behind_list_end). The lists must be exactly those of
// testing every candidate (--no-occlusion-cull), hit for hit, weight for weight, for every
// K, both compositing methods, with and without surface merging, on wide cones (small
// images) where most cones have far more hits than K.
#include <gtest/gtest.h>

#include <cstdio>
#include <ostream>
#include <random>
#include <span>
#include <string>

#include "accel/accel.h"
#include "core/scene_io/tessellate.h"
#include "shading/integrator.h"
#include "tests/unit/scene_builders.h"
#include "tests/unit/shading/row_traces.h"

namespace ct {
namespace {

// Clusters of small opaque and translucent spheres (standalone hits) in front of and among
// tessellated cylinders (surfaces whose facets merge), through a steep floor of coplanar
// triangles (a plane group whose pieces merge).
Scene mixed_scene() {
  Scene s = test::empty_scene(24, 12, 40);
  Material glass = s.materials[0];
  glass.name = "glass";
  glass.transmittance = 0.5;
  s.materials.push_back(glass);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 400; ++k)
    test::add_sphere(s, {2.5 * u(rng), 2.5 * u(rng), 2.0 * u(rng)}, 0.05 + 0.1 * (u(rng) + 1), k % 5 == 0 ? 1 : 0);
  for (int k = 0; k < 12; ++k) {
    ConeSpec c;
    c.base = {2.5 * u(rng), 2.5 * u(rng), 1.5 * u(rng)};
    c.apex = c.base + normalize(Vec3{u(rng), u(rng), 0.5 * u(rng)}) * (2.0 + u(rng));
    c.base_radius = k < 4 ? 0.8 + 0.2 * u(rng)
                          : 0.1 + 0.15 * (u(rng) + 1);  // a few thick: spheres between their facets
    c.apex_radius = c.base_radius;
    append_tessellated_cone(s, c, 16, 0, SourceLoc{});
  }
  // Steep, through the clusters: a cone meets pieces of it at many depths, some in front
  // of K spheres and some behind them, that merge into one hit.
  test::add_triangle_grid(s, 8, 3, [](double, double y) { return -1.5 * y; });
  s.finalize();
  return s;
}

// A floor of small coplanar tiles seen at a grazing angle, with small spheres standing on
// it: a wide cone meets tiles in front of its nearest spheres and, in the same plane, far
// behind them. Depth-first culling must not settle such a cone at the spheres, or the far
// tiles that merge into the near ones would be missed.
Scene grazing_floor() {
  Scene s = test::empty_scene(16, 10, 40);
  s.camera.from = {0, -10, 0.6};
  s.camera.at = {0, 0, 0};
  s.camera.up = {0, 0, 1};
  test::add_triangle_grid(s, 24, 8, [](double, double) { return 0.0; });
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 150; ++k) {
    const double r = 0.04 + 0.04 * (u(rng) + 1);
    test::add_sphere(s, {7 * u(rng), 7 * u(rng), r}, r);
  }
  s.finalize();
  return s;
}

struct Config {
  int k;
  CompositeMethod composite;
  bool surface_merge;
};

// Renders every pixel with and without occlusion culling and compares the hit lists;
// `skipped`: how many candidates the list end skipped.
void expect_same_lists(const Scene& s, int res, const Config& c, const std::string& what, uint64_t* skipped) {
  RenderOptions o;
  o.width = o.height = res;
  o.hitlist = c.k;
  o.composite = c.composite;
  o.surface_merge = c.surface_merge;
  RenderOptions every = o;
  every.occlusion_cull = false;
  const Camera cam = make_camera(s, o);
  const std::unique_ptr<Accel> accel = make_accel(AccelKind::embree_fatray, s, {cam.eye(), cam.tan_spread()});
  test::RowTraces culled(s, *accel, o), tested(s, *accel, every);
  RenderCounters cc, ct;
  for (int y = 0; y < res; ++y) {
    culled.render_row(y, cc);
    tested.render_row(y, ct);
    for (int x = 0; x < res; ++x) {
      const PixelTrace &a = culled.trace(x), &b = tested.trace(x);
      const PixelResult &pa = culled.result(x), &pb = tested.result(x);
      const std::string at = what + " pixel " + std::to_string(x) + "," + std::to_string(y);
      ASSERT_EQ(a.hits.size(), b.hits.size()) << at;
      for (size_t i = 0; i < a.hits.size(); ++i) {
        ASSERT_EQ(a.hits[i].prim, b.hits[i].prim) << at;
        ASSERT_EQ(a.hits[i].coverage, b.hits[i].coverage) << at;
        ASSERT_EQ(a.hits[i].mask, b.hits[i].mask) << at;
        ASSERT_EQ(a.hits[i].depth, b.hits[i].depth) << at;
        ASSERT_EQ(a.weights[i], b.weights[i]) << at;
      }
      ASSERT_EQ(pa.rgb.x, pb.rgb.x) << at;
      ASSERT_EQ(pa.alpha, pb.alpha) << at;
      ASSERT_LE(a.hits_total, b.hits_total) << at;
    }
  }
  EXPECT_EQ(ct.behind_list_end, 0u) << what;
  *skipped = cc.behind_list_end;
}

// `few`: three of the six settings, for a scene whose cones hold many hits (slow to test
// every candidate of, under the sanitizers most of all).
void check_scene(const Scene& s, int res, const std::string& name, bool few = false) {
  const Config configs[] = {{1, CompositeMethod::mask, true},    {8, CompositeMethod::mask, true},
                            {4, CompositeMethod::scalar, false}, {3, CompositeMethod::mask, true},
                            {2, CompositeMethod::scalar, true},  {1, CompositeMethod::mask, false}};
  for (const Config& c : few ? std::span(configs, 3) : std::span(configs)) {
    const std::string what = name + " K=" + std::to_string(c.k) + " " + name_of(c.composite) +
                             (c.surface_merge ? "" : " no-surface-merge");
    uint64_t skipped = 0;
    expect_same_lists(s, res, c, what, &skipped);
    if (::testing::Test::HasFatalFailure()) return;
    std::printf("%s: %llu candidates skipped behind the list's end\n", what.c_str(),
                static_cast<unsigned long long>(skipped));
    if (c.k == 1) {
      EXPECT_GT(skipped, 0u) << what << ": the skip must be exercised";
    }
  }
}

TEST(RenderListEnd, MixedSpheresCylindersAndPlaneGroups) { check_scene(mixed_scene(), 24, "mixed"); }

TEST(RenderListEnd, GrazingFloorUnderSpheres) { check_scene(grazing_floor(), 16, "grazing floor"); }

struct SpdCase {
  const char* name;
  int res;  // small: wide cones, most of them holding far more hits than K
  bool few = false;
};

void PrintTo(const SpdCase& c, std::ostream* os) { *os << c.name << " at " << c.res << "x" << c.res; }

class RenderListEndSpd : public ::testing::TestWithParam<SpdCase> {};

TEST_P(RenderListEndSpd, SameListsAsTestingEveryCandidate) {
  const Scene s = load_scene(std::string(CT_SHARED_DIR) + "/spd/" + GetParam().name + ".nff");
  check_scene(s, GetParam().res, GetParam().name, GetParam().few);
}

// Spheres alone (balls), triangles of their own (mount), triangle meshes in plane groups
// (teapot), cylinders and spheres (tree: 40 pixels wide keeps its 250 hits per cone at 20
// down to a few dozen, and the test's time with them).
INSTANTIATE_TEST_SUITE_P(Scenes, RenderListEndSpd,
                         ::testing::Values(SpdCase{"balls", 20}, SpdCase{"mount", 20}, SpdCase{"teapot", 20},
                                           SpdCase{"tree", 40, true}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace ct
