// Every Embree strategy against brute force: the same hits for every pixel cone (culling
// only removes primitives that cannot be hit; the exact tests are shared) and the same
// image to 1e-6, on every SPD scene at a small resolution and on random scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "accel/accel.h"
#include "shading/integrator.h"
#include "tests/unit/scene_builders.h"
#include "tests/unit/shading/row_traces.h"

namespace ct {
namespace {

std::vector<uint32_t> hits_of(const Scene& s, const Accel& a, const ConeFrame& f) {
  std::vector<uint32_t> hits;
  ConeCounters cc;
  auto visit = [&](uint32_t prim) {
    ConeHit h;
    if (test_candidate(s, f, prim, CoverageMethod::exact, &h, cc)) hits.push_back(prim);
  };
  a.cone_candidates(f, ConeKind::primary, CandidateSink(visit), cc);
  std::sort(hits.begin(), hits.end());
  return hits;
}

void expect_same_as_brute(const Scene& scene, int res, const char* name) {
  RenderOptions o;
  o.width = o.height = res;
  const Camera cam = make_camera(scene, o);
  const CullingHints hints{cam.eye(), cam.tan_spread()};
  const std::unique_ptr<Accel> brute = make_brute_force_accel(scene);
  const RenderResult ref = render_pixels({scene, *brute, o}, nullptr);
  for (AccelKind k : {AccelKind::embree_box, AccelKind::embree_fatray}) {
    const std::unique_ptr<Accel> accel = make_accel(k, scene, hints);
    int differing_pixels = 0;
    for (int y = 0; y < res; ++y)
      for (int x = 0; x < res; ++x) {
        const ConeFrame f = ConeFrame::from(cam.primary_cone(x, y));
        differing_pixels += hits_of(scene, *brute, f) != hits_of(scene, *accel, f);
      }
    EXPECT_EQ(differing_pixels, 0) << name << " " << name_of(k);
    const RenderResult img = render_pixels({scene, *accel, o}, nullptr);
    double max_diff = 0;
    int worst_x = 0, worst_y = 0;
    for (int y = 0; y < res; ++y)
      for (int x = 0; x < res; ++x)
        for (int c = 0; c < 4; ++c) {
          const double d = std::fabs(ref.film.pixel(x, y)[c] - img.film.pixel(x, y)[c]);
          if (d > max_diff) max_diff = d, worst_x = x, worst_y = y;
        }
    EXPECT_LE(max_diff, 1e-6) << name << " " << name_of(k) << " at pixel " << worst_x << "," << worst_y;
    // Depth-first culling changes which hidden candidates get evaluated, not the image;
    // culling over the whole depth at once evaluates exactly what brute force does.
    RenderOptions whole = o;
    whole.depth_first = false;
    const RenderResult ref_whole = render_pixels({scene, *brute, whole}, nullptr);
    const RenderResult img_whole = render_pixels({scene, *accel, whole}, nullptr);
    const ConeCounters a = img_whole.counters.of(ConeKind::primary), b = ref_whole.counters.of(ConeKind::primary);
    EXPECT_EQ(a.hits, b.hits) << name << " " << name_of(k);
    EXPECT_LE(a.candidates, b.candidates) << name << " " << name_of(k);
    EXPECT_LE(img.counters.of(ConeKind::primary).candidates, b.candidates) << name << " " << name_of(k);
    for (int y = 0; y < res; ++y)
      for (int x = 0; x < res; ++x)
        for (int c = 0; c < 4; ++c)
          ASSERT_EQ(img_whole.film.pixel(x, y)[c], img.film.pixel(x, y)[c])
              << name << " depth first at " << x << "," << y;
  }
}

// Packets of neighbouring primary cones (Accel::primary_candidates) hand over the same
// candidates as one cone at a time, and the image is the same with and without them.
void expect_packets_match_single_cones(const Scene& scene, int res, const char* name) {
  RenderOptions o;
  o.width = o.height = res;
  const Camera cam = make_camera(scene, o);
  const CullingHints hints{cam.eye(), cam.tan_spread()};
  const std::unique_ptr<Accel> accel = make_accel(AccelKind::embree_fatray, scene, hints);
  ASSERT_TRUE(accel->batches_primary_cones()) << name;
  int lists = 0;
  for (int y = 0; y < res; ++y)
    for (int x0 = 0; x0 < res; x0 += Accel::kConeBatch) {
      const int n = std::min(Accel::kConeBatch, res - x0);
      ConeFrame frames[Accel::kConeBatch];
      std::vector<uint32_t> batch[Accel::kConeBatch];
      for (int i = 0; i < n; ++i) {
        frames[i] = ConeFrame::from(cam.primary_cone(x0 + i, y));
        if ((x0 + y) % 3 == 1) frames[i].z_far = 0.5 * (frames[i].z_far + frames[i].z_near) + 1.0;  // depth-limited
      }
      ASSERT_TRUE(accel->primary_candidates(frames, n, batch)) << name;
      for (int i = 0; i < n; ++i) {
        std::vector<uint32_t> single;
        ConeCounters cc;
        auto keep = [&](uint32_t p) { single.push_back(p); };
        accel->cone_candidates(frames[i], ConeKind::primary, CandidateSink(keep), cc);
        std::sort(single.begin(), single.end());
        std::sort(batch[i].begin(), batch[i].end());
        ASSERT_EQ(single, batch[i]) << name << " pixel " << x0 + i << "," << y;
        lists += !single.empty();
      }
    }
  EXPECT_GT(lists, res * res / 10) << name;
  RenderOptions single = o;
  single.packets = false;
  const RenderResult a = render_pixels({scene, *accel, o}, nullptr),
                     b = render_pixels({scene, *accel, single}, nullptr);
  for (int y = 0; y < res; ++y)
    for (int x = 0; x < res; ++x)
      for (int c = 0; c < 4; ++c)
        ASSERT_EQ(a.film.pixel(x, y)[c], b.film.pixel(x, y)[c]) << name << " " << x << "," << y;
}

class SpdScenes : public ::testing::TestWithParam<const char*> {};

TEST_P(SpdScenes, PacketsMatchSingleCones) {
  const std::string path = std::string(CT_SHARED_DIR) + "/spd/" + GetParam() + ".nff";
  const Scene scene = load_scene(path);
  expect_packets_match_single_cones(scene, 37, GetParam());
}

TEST_P(SpdScenes, EmbreeStrategiesMatchBruteForce) {
  const std::string path = std::string(CT_SHARED_DIR) + "/spd/" + GetParam() + ".nff";
  const Scene scene = load_scene(path);
  expect_same_as_brute(scene, 20, GetParam());
}

INSTANTIATE_TEST_SUITE_P(All, SpdScenes,
                         ::testing::Values("balls", "gears", "mount", "rings", "teapot", "tetra", "tree", "balls-1",
                                           "balls-2"));

TEST(RandomScenes, EmbreeStrategiesMatchBruteForce) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 6; ++trial) {
    Scene s = test::empty_scene(24, 8, 40);
    const int n = 40 + trial * 30;
    for (int i = 0; i < n; ++i) {
      const Vec3 c{2.5 * u(rng), 2.5 * u(rng), 2.5 * u(rng)};
      // Sub-pixel to screen-filling sizes.
      const double size = std::exp(-6 + 7 * (u(rng) + 1) / 2);
      if (i % 3 == 0) test::add_sphere(s, c, size);
      else
        test::add_polygon(s, {c, c + Vec3{size * u(rng), size * u(rng), size * u(rng)},
                              c + Vec3{size * u(rng), size * u(rng), size * u(rng)}});
    }
    if (trial % 2) test::add_plane(s, {0, 0, -3}, {0.1, 0.2, 1});
    s.finalize();
    expect_same_as_brute(s, 24, "random");
    expect_packets_match_single_cones(s, 24, "random");
  }
}

// Depth-first culling stops at the previous cone's settled depth, and must still find every
// coplanar piece a visible hit merges with: a tilted floor of 1,152 abutting triangles
// (cones on tile edges merge 2 to 4 of them), spheres above it and a wall behind.
class DepthFirst : public ::testing::TestWithParam<double> {};

TEST_P(DepthFirst, SameImageWithMergesAndRepeats) {
  Scene s = test::empty_scene(64, 10.0, 40.0);
  // GetParam(): the floor's slope along the view; small is grazing, where one cone's
  // footprint spans a wide range of depths.
  const Vec3 u = normalize(Vec3{1, 0, 0}), v = normalize(Vec3{0, GetParam(), -1}), origin{0, -1, 0};
  const int n = 24;
  const double side = 8.0 / n;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec3 a = origin + u * ((i - n / 2) * side) + v * ((j - n / 2) * side);
      const Vec3 b = a + u * side, c = a + u * side + v * side, d = a + v * side;
      test::add_polygon(s, {a, b, c});
      test::add_polygon(s, {a, c, d});
    }
  for (int k = 0; k < 6; ++k) test::add_sphere(s, {-2.5 + k, 0.5 + 0.2 * k, 1.0 - 0.3 * k}, 0.3 + 0.05 * k);
  // Spheres resting on the floor: at their feet a cone sees a visible floor tile in front
  // and the sphere above it, while coplanar tiles behind the sphere would still merge into
  // the visible one (settled_depth must reach past them).
  const Vec3 up = normalize(cross(u, v)) * (cross(u, v).z > 0 ? 1.0 : -1.0);
  for (int k = 0; k < 8; ++k) {
    const double r = 0.15 + 0.05 * k;
    test::add_sphere(s, origin + u * (-3.2 + 0.9 * k) + v * (-2.0 + 0.6 * k) + up * r, r);
  }
  // A wall through the floor: cones at its foot see floor tiles in front of it, and the
  // coplanar tiles behind it would merge into the visible ones.
  test::add_polygon(s, {{-6, -6, -2}, {6, -6, -2}, {6, 6, -2}, {-6, 6, -2}});
  s.finalize();
  RenderOptions o;
  o.width = o.height = 64;
  const Camera cam = make_camera(s, o);
  const CullingHints hints{cam.eye(), cam.tan_spread()};
  for (AccelKind k : {AccelKind::embree_box, AccelKind::embree_fatray}) {
    const std::unique_ptr<Accel> accel = make_accel(k, s, hints);
    RenderOptions whole = o;
    whole.depth_first = false;
    const RenderResult a = render_pixels({s, *accel, o}, nullptr), b = render_pixels({s, *accel, whole}, nullptr);
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x)
        for (int c = 0; c < 4; ++c)
          ASSERT_EQ(a.film.pixel(x, y)[c], b.film.pixel(x, y)[c]) << name_of(k) << " " << x << "," << y;
    EXPECT_GT(a.counters.merged_hits, 100u) << name_of(k);
    // The hit lists themselves, pixel by pixel, each row one run (so that each cone but the
    // first of a row is predicted from its left neighbour).
    test::RowTraces pa(s, *accel, o), pb(s, *accel, whole);
    RenderCounters ca, cb;
    for (int y = 0; y < 64; ++y) {
      pa.render_row(y, ca);
      pb.render_row(y, cb);
      for (int x = 0; x < 64; ++x) {
        const PixelTrace &ta = pa.trace(x), &tb = pb.trace(x);
        ASSERT_EQ(ta.hits.size(), tb.hits.size()) << name_of(k) << " " << x << "," << y;
        for (size_t i = 0; i < ta.hits.size(); ++i) {
          ASSERT_EQ(ta.hits[i].prim, tb.hits[i].prim) << name_of(k) << " " << x << "," << y;
          ASSERT_EQ(ta.hits[i].coverage, tb.hits[i].coverage) << name_of(k) << " " << x << "," << y;
          ASSERT_EQ(ta.hits[i].mask, tb.hits[i].mask) << name_of(k) << " " << x << "," << y;
          ASSERT_EQ(ta.hits[i].depth, tb.hits[i].depth) << name_of(k) << " " << x << "," << y;
        }
      }
    }
    EXPECT_GT(ca.depth_first_repeats, 0u) << name_of(k);
    EXPECT_GT(a.counters.depth_first_repeats, 0u) << name_of(k);
    EXPECT_EQ(b.counters.depth_first_repeats, 0u) << name_of(k);
    EXPECT_LT(a.counters.of(ConeKind::primary).candidates, b.counters.of(ConeKind::primary).candidates) << name_of(k);
  }
}

INSTANTIATE_TEST_SUITE_P(Slopes, DepthFirst, ::testing::Values(1.33, 0.3, 0.08, 0.02));

// The same for the facets of tessellated cylinders, which merge into one hit per sheet:
// on SPD's rings (4,200 cylinders, 16 facets each), depth-first culling and occlusion
// culling must still find every facet that merges into a visible one (mergeable, and
// settled_depth reaching past the cylinder's bounding sphere), so that the hit lists equal
// those of culling over the whole depth and of testing every candidate.
TEST(CylinderMerges, SameHitsDepthFirstAndTestingEveryCandidate) {
  const Scene s = load_scene(std::string(CT_SHARED_DIR) + "/spd/rings.nff");
  constexpr int kRes = 32;
  RenderOptions o;
  o.width = o.height = kRes;
  const Camera cam = make_camera(s, o);
  const CullingHints hints{cam.eye(), cam.tan_spread()};
  RenderOptions whole = o, every = o;
  whole.depth_first = false;
  every.occlusion_cull = false;
  for (AccelKind k : {AccelKind::embree_box, AccelKind::embree_fatray}) {
    const std::unique_ptr<Accel> accel = make_accel(k, s, hints);
    test::RowTraces pa(s, *accel, o), pb(s, *accel, whole), pc(s, *accel, every);
    RenderCounters ca, cb, cc;
    for (int y = 0; y < kRes; ++y) {
      pa.render_row(y, ca);
      pb.render_row(y, cb);
      pc.render_row(y, cc);
      for (int x = 0; x < kRes; ++x) {
        const PixelTrace &ta = pa.trace(x), &tb = pb.trace(x), &tc = pc.trace(x);
        for (const PixelTrace* t : {&tb, &tc}) {
          ASSERT_EQ(ta.hits.size(), t->hits.size()) << name_of(k) << " " << x << "," << y;
          for (size_t i = 0; i < ta.hits.size(); ++i) {
            ASSERT_EQ(ta.hits[i].prim, t->hits[i].prim) << name_of(k) << " " << x << "," << y;
            ASSERT_EQ(ta.hits[i].coverage, t->hits[i].coverage) << name_of(k) << " " << x << "," << y;
            ASSERT_EQ(ta.hits[i].mask, t->hits[i].mask) << name_of(k) << " " << x << "," << y;
          }
        }
      }
    }
    EXPECT_GT(ca.surface_merged_hits, 500u) << name_of(k);
    EXPECT_GT(ca.depth_first_repeats, 0u) << name_of(k);
    EXPECT_LT(ca.of(ConeKind::primary).coverage_evals, cc.of(ConeKind::primary).coverage_evals) << name_of(k);
  }
}

// Counts mean the same for every strategy (DESIGN.md): candidates are what culling hands to
// the in/out test, one per primitive handed over; brute force hands over every primitive.
TEST(Counting, CandidatesAreWhatCullingHandsOver) {
  const Scene scene = load_scene(std::string(CT_SHARED_DIR) + "/spd/teapot.nff");
  RenderOptions o;
  o.width = o.height = 24;
  const Camera cam = make_camera(scene, o);
  const CullingHints hints{cam.eye(), cam.tan_spread()};
  for (AccelKind k : {AccelKind::brute, AccelKind::embree_box, AccelKind::embree_fatray}) {
    const std::unique_ptr<Accel> accel = make_accel(k, scene, hints);
    ConeCounters total;
    uint64_t emitted = 0, touching = 0;
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 24; ++x) {
        const ConeFrame f = ConeFrame::from(cam.primary_cone(x, y));
        ConeCounters cc;
        auto visit = [&](uint32_t p) {
          ++emitted;
          touching += cone_may_touch(scene, f, p);
        };
        accel->cone_candidates(f, ConeKind::primary, CandidateSink(visit), cc);
        if (k == AccelKind::brute) {
          EXPECT_EQ(cc.candidates, scene.prim_count());
        }
        total += cc;
      }
    EXPECT_EQ(emitted, total.candidates) << name_of(k);
    EXPECT_EQ(total.inout_tests, 0u) << name_of(k) << ": the caller runs the in/out tests";
    EXPECT_GT(touching, 0u) << name_of(k);
    if (k != AccelKind::brute) {
      EXPECT_LT(total.candidates, 24u * 24u * scene.prim_count() / 10) << name_of(k);
    }
  }
}

// Ray mode counts its primitive tests (issue 17: tests per ray beside Havran's N_IT): brute
// force every primitive per closest ray; Embree the exact tests its traversal asks for,
// which include the hit primitive, and far fewer; shadow rays toward the lights likewise.
TEST(Counting, RayTestsAreThePrimitiveTestsRun) {
  const Scene scene = load_scene(std::string(CT_SHARED_DIR) + "/spd/teapot.nff");
  RenderOptions o;
  o.width = o.height = 24;
  const Camera cam = make_camera(scene, o);
  const CullingHints hints{cam.eye(), cam.tan_spread()};
  const std::unique_ptr<Accel> brute = make_accel(AccelKind::brute, scene, hints);
  for (AccelKind k : {AccelKind::embree_box, AccelKind::embree_fatray}) {
    const std::unique_ptr<Accel> accel = make_accel(k, scene, hints);
    uint64_t tests = 0, brute_tests = 0, shadow_tests = 0, rays = 0, hits = 0;
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 24; ++x) {
        const Cone c = cam.primary_cone(x, y);
        const Ray ray{c.origin, c.dir, c.t_min, INFINITY};
        RayHit hit, brute_hit;
        uint64_t t = 0;
        const bool any = accel->ray_closest(ray, &hit, &t);
        ASSERT_EQ(any, brute->ray_closest(ray, &brute_hit, &brute_tests));
        ++rays;
        EXPECT_GE(t, any ? 1u : 0u) << name_of(k) << " " << x << "," << y << ": a hit needs a test";
        tests += t;
        if (!any) continue;
        ++hits;
        for (const Light& l : scene.lights) {
          const Vec3 d = normalize(l.position - hit.point);
          const Ray shadow{hit.point, d, 1e-6, length(l.position - hit.point)};
          accel->ray_occluded(shadow, hit.prim, &shadow_tests);
        }
      }
    EXPECT_EQ(brute_tests, rays * scene.prim_count());
    EXPECT_GT(hits, rays / 4) << name_of(k);
    EXPECT_LT(tests, brute_tests / 20) << name_of(k);
    EXPECT_GT(shadow_tests, 0u) << name_of(k) << ": shadow rays count their tests too";
  }
}

}  // namespace
}  // namespace ct
