// The Warnock driver against the per-pixel path: the same image (max abs difference
// 1e-6) and the same hit lists, and block cones that never lose a pixel's candidate.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <random>
#include <set>

#include "accel/warnock.h"
#include "shading/cone_renderer.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

struct PixelHits {
  std::vector<uint32_t> prims;
  std::vector<double> coverage;
};

PixelHits hits_of(const PixelTrace& t) {
  PixelHits h;
  for (const ConeHit& c : t.hits) {
    h.prims.push_back(c.prim);
    h.coverage.push_back(c.coverage);
  }
  return h;
}

void expect_warnock_equals_per_pixel(const Scene& scene, int res, AccelKind kind, const WarnockOptions& wo,
                                     const char* name) {
  RenderOptions o;
  o.width = o.height = res;
  const Camera cam = make_camera(scene, o);
  const std::unique_ptr<Accel> accel = make_accel(kind, scene, {cam.eye(), cam.tan_spread()});
  const RenderSetup setup(scene, *accel, cam, o);
  const ConeRenderer renderer(setup);
  const WarnockDriver driver(scene, *accel, cam, wo);
  std::mutex m;
  int visited = 0, differing_lists = 0;
  double max_diff = 0;
  driver.run([&](const WarnockBlock& b) {
    RenderScratch scratch;  // this call's own: blocks render concurrently
    for (int y = b.y0; y < b.y1; ++y)
      for (int x = b.x0; x < b.x1; ++x) {
        RenderCounters c1, c2;
        PixelTrace t1, t2;
        PixelResult ref, got;
        renderer.render_run({y, x, x + 1}, scratch, c1, &ref, &t1);
        renderer.render_run({y, x, x + 1, false, false, &b.candidates}, scratch, c2, &got, &t2);
        const PixelHits h1 = hits_of(t1), h2 = hits_of(t2);
        bool same = h1.prims == h2.prims;
        for (size_t i = 0; same && i < h1.coverage.size(); ++i)
          same = std::fabs(h1.coverage[i] - h2.coverage[i]) <= 1e-12;
        const double d = std::max({std::fabs(ref.rgb.x - got.rgb.x), std::fabs(ref.rgb.y - got.rgb.y),
                                   std::fabs(ref.rgb.z - got.rgb.z), std::fabs(ref.alpha - got.alpha)});
        std::lock_guard<std::mutex> lock(m);
        ++visited;
        differing_lists += !same;
        max_diff = std::max(max_diff, d);
      }
  });
  EXPECT_EQ(visited, res * res) << name;
  EXPECT_EQ(differing_lists, 0) << name;
  EXPECT_LE(max_diff, 1e-6) << name;
}

TEST(Warnock, SixSpheresEqualsPerPixel) {
  const Scene scene = load_scene(std::string(CT_SOURCE_DIR) + "/scenes/six_spheres.json");
  for (int min_block : {1, 4, 16}) {
    WarnockOptions wo;
    wo.min_block = min_block;
    expect_warnock_equals_per_pixel(scene, 96, AccelKind::brute, wo, "six_spheres");
  }
  WarnockOptions unchanged;
  unchanged.stop_unchanged = 2;
  expect_warnock_equals_per_pixel(scene, 96, AccelKind::embree_box, unchanged, "six_spheres unchanged");
}

TEST(Warnock, OpaqueCoverPrunesHiddenPrimitivesExactly) {
  // A big sphere in front of a wall of small spheres and a back polygon: blocks inside the
  // big sphere's outline keep only it.
  Scene s = test::empty_scene(48, 10, 40);
  test::add_sphere(s, {0, 0, 2}, 1.8);
  for (int i = 0; i < 25; ++i) test::add_sphere(s, {-2.0 + 1.0 * (i % 5), -2.0 + 1.0 * (i / 5), -1}, 0.4);
  test::add_polygon(s, {{-6, -6, -3}, {6, -6, -3}, {6, 6, -3}, {-6, 6, -3}});
  s.finalize();
  RenderOptions o;
  o.width = o.height = 48;
  const Camera cam = make_camera(s, o);
  const std::unique_ptr<Accel> brute = make_brute_force_accel(s);
  const WarnockDriver driver(s, *brute, cam, WarnockOptions{});
  const WarnockCounters c = driver.run([](const WarnockBlock&) {});
  EXPECT_GT(c.opaque_blocks, 0u);
  expect_warnock_equals_per_pixel(s, 48, AccelKind::brute, WarnockOptions{}, "opaque cover");
}

class WarnockSpd : public ::testing::TestWithParam<const char*> {};

TEST_P(WarnockSpd, EqualsPerPixel) {
  const Scene scene = load_scene(std::string(CT_SHARED_DIR) + "/spd/" + GetParam() + ".nff");
  expect_warnock_equals_per_pixel(scene, 24, AccelKind::embree_fatray, WarnockOptions{}, GetParam());
}

INSTANTIATE_TEST_SUITE_P(All, WarnockSpd,
                         ::testing::Values("balls", "gears", "mount", "rings", "teapot", "tetra", "tree"));

Scene random_scene(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-1, 1);
  Scene s = test::empty_scene(32, 8, 40);
  for (int i = 0; i < n; ++i) {
    const Vec3 c{2.5 * u(rng), 2.5 * u(rng), 2.5 * u(rng)};
    // From sub-pixel (a pixel is ~0.06 wide at the origin) to screen-filling.
    const double size = std::exp(-7 + 9 * (u(rng) + 1) / 2);
    if (i % 3 == 0) test::add_sphere(s, c, size);
    else
      test::add_polygon(s, {c, c + Vec3{size * u(rng), size * u(rng), size * u(rng)},
                            c + Vec3{size * u(rng), size * u(rng), size * u(rng)}});
  }
  s.finalize();
  return s;
}

TEST(Warnock, RandomScenesEqualPerPixel) {
  std::mt19937_64 rng(17);
  for (int trial = 0; trial < 5; ++trial) {
    const Scene s = random_scene(rng, 20 + 25 * trial);
    expect_warnock_equals_per_pixel(s, 32, trial % 2 ? AccelKind::brute : AccelKind::embree_box, WarnockOptions{},
                                    "random");
  }
}

TEST(Warnock, BlockConesNeverLoseAPixelsCandidate) {
  std::mt19937_64 rng(23);
  int checked = 0, lost = 0;
  for (int trial = 0; trial < 4; ++trial) {
    const Scene s = random_scene(rng, 60);
    RenderOptions o;
    o.width = o.height = 32;
    const Camera cam = make_camera(s, o);
    const std::unique_ptr<Accel> brute = make_brute_force_accel(s);
    WarnockOptions wo;
    wo.opaque_cover = false;  // hidden primitives legitimately leave a covered block's list
    wo.min_block = 1;
    const WarnockDriver driver(s, *brute, cam, wo);
    std::mutex m;
    driver.run([&](const WarnockBlock& b) {
      const std::set<uint32_t> inherited(b.candidates.begin(), b.candidates.end());
      for (int y = b.y0; y < b.y1; ++y)
        for (int x = b.x0; x < b.x1; ++x) {
          const ConeFrame f = ConeFrame::from(cam.primary_cone(x, y));
          for (uint32_t p = 0; p < s.prim_count(); ++p) {
            ConeHit h;
            ConeCounters cc;
            if (!cone_coverage(s, f, p, CoverageMethod::exact, &h, cc)) continue;
            std::lock_guard<std::mutex> lock(m);
            ++checked;
            if (!inherited.count(p)) ++lost;
          }
        }
    });
  }
  std::printf("block cones: %d pixel hits checked, %d lost\n", checked, lost);
  EXPECT_GT(checked, 2000);
  EXPECT_EQ(lost, 0);
}

// leaf_block_of (what --driver auto samples) names the block the recursion hands each pixel
// to, when no early stop ends it sooner: a plane fills the view (no background) and the
// opaque cover is off, at sizes that split unevenly.
TEST(Warnock, LeafBlockOfIsTheBlockThatRendersThePixel) {
  for (const auto [w, h, min_block] : {std::array<int, 3>{37, 23, 4}, {64, 64, 4}, {50, 9, 1}, {17, 40, 8}}) {
    Scene s = test::empty_scene(w);
    s.camera.width = w;
    s.camera.height = h;
    test::add_plane(s, {0, 0, 0}, {0, 0, 1});
    RenderOptions o;
    o.width = w;
    o.height = h;
    const Camera cam = make_camera(s, o);
    const std::unique_ptr<Accel> brute = make_brute_force_accel(s);
    WarnockOptions wo;
    wo.opaque_cover = false;
    wo.min_block = min_block;
    const WarnockDriver driver(s, *brute, cam, wo);
    std::mutex m;
    int pixels = 0, wrong = 0;
    driver.run([&](const WarnockBlock& b) {
      const std::array<int, 4> block{b.x0, b.y0, b.x1, b.y1};
      std::lock_guard<std::mutex> lock(m);
      for (int y = b.y0; y < b.y1; ++y)
        for (int x = b.x0; x < b.x1; ++x, ++pixels) wrong += driver.leaf_block_of(x, y) != block;
    });
    EXPECT_EQ(pixels, w * h) << w << "x" << h;
    EXPECT_EQ(wrong, 0) << w << "x" << h << " min block " << min_block;
  }
}

}  // namespace
}  // namespace ct
