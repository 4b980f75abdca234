// Hybrid mode (shading/hybrid.h): the pixels the cones do not mark stay cone mode's to the
// bit, the marked ones keep the cone or take ray mode's value, the indicators fire where
// the cone's one representative point can be wrong and not where it cannot, the ray
// sampler's own error estimate vanishes where its rays agree, and on figure 2 the hybrid
// image lies nearer a converged reference than cone mode's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "accel/accel.h"
#include "shading/hybrid.h"
#include "shading/integrator.h"
#include "tests/unit/film_compare.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

int channel(const Film& f, const std::string& name) {
  for (int c = 0; c < f.channels(); ++c)
    if (f.channel_names()[c] == name) return c;
  ADD_FAILURE() << "no channel " << name;
  return 0;
}

// Relative RMSE over R, G, B: the RMSE over the reference's mean.
double relative_rmse(const Film& img, const Film& ref) {
  double se = 0, sum = 0;
  for (int y = 0; y < ref.height(); ++y)
    for (int x = 0; x < ref.width(); ++x)
      for (int c = kR; c <= kB; ++c) {
        const double d = img.pixel(x, y)[c] - ref.pixel(x, y)[c];
        se += d * d;
        sum += ref.pixel(x, y)[c];
      }
  const double n = 3.0 * ref.width() * ref.height();
  return std::sqrt(se / n) / (sum / n);
}

Scene figure2() { return load_scene(std::string(CT_SOURCE_DIR) + "/scenes/figure2.json"); }

TEST(HybridMode, UnmarkedPixelsAreConeModesAndMarkedOnesKeepItOrTakeRays) {
  const Scene scene = figure2();
  const std::unique_ptr<Accel> accel = make_brute_force_accel(scene);
  RenderOptions o;
  o.width = o.height = 48;
  // Through render(), as hybrid mode's cone pass: the same driver (--driver auto) for both.
  const RenderResult cone = render({scene, *accel, o}, nullptr);
  o.mode = RenderMode::hybrid;
  const RenderResult hybrid = render({scene, *accel, o}, nullptr);
  const int unsure = channel(hybrid.film, "hybrid.unsure"), rays = channel(hybrid.film, "hybrid.rays");
  uint64_t marked = 0, kept = 0, refined = 0, ray_sum = 0;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 48; ++x) {
      const float* h = hybrid.film.pixel(x, y);
      const float* c = cone.film.pixel(x, y);
      const bool same = std::memcmp(h, c, sizeof(float) * kBaseChannels) == 0;
      ray_sum += static_cast<uint64_t>(h[rays]);
      if (h[unsure] == 0) {
        EXPECT_TRUE(same) << x << "," << y << ": an unmarked pixel is cone mode's";
        EXPECT_EQ(h[rays], 0) << x << "," << y;
        continue;
      }
      ++marked;
      EXPECT_GE(h[rays], kHybridFirstSpp) << x << "," << y << ": a marked pixel gets its first batch";
      (same ? kept : refined) += 1;
    }
  const HybridCounters& hc = hybrid.hybrid;
  EXPECT_EQ(hc.marked, marked);
  EXPECT_EQ(hc.cone_kept + hc.refined, marked);
  EXPECT_EQ(hc.refined, refined);  // a refined pixel differs from the cone (its rays disagreed)
  EXPECT_EQ(hc.rays, ray_sum);
  EXPECT_EQ(hybrid.counters.primary_rays, ray_sum);
  EXPECT_GT(marked, 48u * 48u / 50) << "figure 2 has checks, penumbras and silhouettes";
  EXPECT_LT(marked, 48u * 48u) << "and pixels the cones are sure of";
  EXPECT_GT(refined, 0u);
  EXPECT_GT(kept, 0u);
  EXPECT_GT(hc.marked_by[3], 0u) << "texture";
  EXPECT_GT(hc.marked_by[2], 0u) << "penumbra";
  EXPECT_GT(hc.marked_by[1], 0u) << "edge";
}

TEST(HybridMode, EdgeAndTextureMarksFallWhereTheFootprintStraddles) {
  // A sphere alone: the silhouette is marked, its middle not.
  {
    Scene s = test::empty_scene(32, 10, 30);
    test::add_sphere(s, {0, 0, 0}, 1.5);
    s.finalize();
    const std::unique_ptr<Accel> accel = make_brute_force_accel(s);
    RenderOptions o;
    o.mode = RenderMode::hybrid;
    const RenderResult r = render({s, *accel, o}, nullptr);
    const int unsure = channel(r.film, "hybrid.unsure");
    int edge_pixels = 0, partial_alpha = 0;
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 32; ++x) {
        const float* p = r.film.pixel(x, y);
        const bool edge = static_cast<uint32_t>(p[unsure]) & kUnsureEdge;
        edge_pixels += edge;
        if (p[kA] > 1e-6 && p[kA] < 1 - 1e-6) {
          ++partial_alpha;
          EXPECT_TRUE(edge) << x << "," << y << " alpha " << p[kA];
        }
      }
    EXPECT_GT(partial_alpha, 20);
    EXPECT_EQ(edge_pixels, partial_alpha) << "only the silhouette";
    EXPECT_EQ(static_cast<uint32_t>(r.film.pixel(16, 16)[unsure]) & kUnsureEdge, 0u);
  }
  // A checkered plane seen face on, squares of 8 pixels: the marks lie on the square
  // edges (every 8th column and row), each mark within a pixel of one.
  {
    Scene s = test::empty_scene(64, 10, 30);
    Material m;
    m.checker = CheckerTexture{{{1, 1, 1}, {0.1, 0.1, 0.1}}, 2 * 10 * std::tan(15 * M_PI / 180) / 8};
    s.materials.push_back(m);
    test::add_plane(s, {0, 0, 0}, {0, 0, 1}, static_cast<uint32_t>(s.materials.size() - 1));
    s.finalize();
    const std::unique_ptr<Accel> accel = make_brute_force_accel(s);
    RenderOptions o;
    o.mode = RenderMode::hybrid;
    o.shadows = false;
    const RenderResult r = render({s, *accel, o}, nullptr);
    const int unsure = channel(r.film, "hybrid.unsure");
    int marked = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x)
        marked += (static_cast<uint32_t>(r.film.pixel(x, y)[unsure]) & kUnsureTexture) != 0;
    // 8 lines each way, each one or two pixels wide, over 64 pixels.
    EXPECT_GE(marked, 2 * 7 * 64 - 100);
    EXPECT_LE(marked, 2 * 2 * 9 * 64);
    EXPECT_LT(r.hybrid.cone_kept + r.hybrid.refined, 64u * 64u);
    EXPECT_EQ(r.hybrid.marked_by[1], 0u) << "one plane fills every footprint: no edge";
  }
}

TEST(HybridMode, TheRaySamplersErrorVanishesWhereItsRaysAgree) {
  Scene s = test::empty_scene(16, 10, 30);
  test::add_sphere(s, {0, 0, 0}, 2.0);
  s.finalize();
  const std::unique_ptr<Accel> accel = make_brute_force_accel(s);
  RenderOptions o;
  o.mode = RenderMode::ray;
  o.spp = 32;
  const RenderSetup setup(s, *accel, o);
  const std::unique_ptr<RaySampler> sampler = make_ray_sampler(setup);
  RenderCounters counters;
  double background = -1, across = -1, one = -1;
  const PixelResult bg = sampler->sample(0, 0, 32, counters, &background, 0);
  // The pixel column through the silhouette's leftmost point, on the middle row.
  double worst = 0;
  for (int x = 0; x < 8; ++x) {
    const PixelResult p = sampler->sample(x, 8, 32, counters, &across, 0);
    if (p.alpha > 0.2 && p.alpha < 0.8) worst = std::max(worst, across);
  }
  sampler->sample(8, 8, 1, counters, &one, 0);
  EXPECT_EQ(background, 0.0);
  EXPECT_EQ(bg.alpha, 0.0);
  EXPECT_GT(worst, 0.0);
  EXPECT_TRUE(std::isinf(one)) << "one ray estimates no error";
  // The sampler is ray mode's pixel.
  const RenderResult ray = render_pixels(setup, nullptr);
  const PixelResult mid = sampler->sample(5, 8, 32, counters, &across, 0);
  EXPECT_EQ(static_cast<float>(mid.rgb.x), ray.film.pixel(5, 8)[kR]);
  EXPECT_EQ(static_cast<float>(mid.alpha), ray.film.pixel(5, 8)[kA]);
}

TEST(HybridMode, AnyThreadCountGivesTheSameBits) {
  const Scene scene = figure2();
  const std::unique_ptr<Accel> accel = make_brute_force_accel(scene);
  RenderOptions o;
  o.mode = RenderMode::hybrid;
  o.width = o.height = 32;
  o.threads = 1;
  const RenderResult one = render({scene, *accel, o}, nullptr);
  o.threads = 2;
  o.tile_size = 5;
  const RenderResult two = render({scene, *accel, o}, nullptr);
  EXPECT_TRUE(test::same_bits(one.film, two.film));
  EXPECT_EQ(one.hybrid.rays, two.hybrid.rays);
}

// Its shadows and silhouettes: the board one plain grey (at 64x64 its checks shrink below a
// pixel within a few rows, where every ray-mode reference short of thousands of rays per
// pixel is itself off by more than the target).
TEST(HybridMode, NearerTheReferenceThanConeModeOnFigure2) {
  SceneLoadOptions plain;
  plain.defines = {{"light_squares", "[0.7, 0.7, 0.7]"}, {"dark_squares", "[0.7, 0.7, 0.7]"}};
  const Scene scene = load_scene(std::string(CT_SOURCE_DIR) + "/scenes/figure2.json", plain);
  RenderOptions o;
  o.width = o.height = 64;
  const Camera cam = make_camera(scene, o);
  const std::unique_ptr<Accel> accel = make_accel(AccelKind::automatic, scene, {cam.eye(), cam.tan_spread()});
  RenderOptions ref = o;
  ref.mode = RenderMode::ray;
  ref.spp = 1024;
  ref.shadow_method = ShadowMethod::ray;
  ref.shadow_rays = 4;
  const RenderResult reference = render_pixels({scene, *accel, ref}, nullptr);
  const double cone = relative_rmse(render_pixels({scene, *accel, o}, nullptr).film, reference.film);
  o.mode = RenderMode::hybrid;
  o.target_error = 0.002;
  const RenderResult hybrid = render({scene, *accel, o}, nullptr);
  const double err = relative_rmse(hybrid.film, reference.film);
  std::printf(
      "figure2 (plain board) 64x64 against ray mode 1024 spp x 4 shadow rays: relative RMSE cone %.4f, "
      "hybrid %.4f (target 0.002; %llu of 4096 pixels marked, %llu refined, %.1f rays per pixel)\n",
      cone, err, static_cast<unsigned long long>(hybrid.hybrid.marked),
      static_cast<unsigned long long>(hybrid.hybrid.refined), double(hybrid.hybrid.rays) / 4096);
  EXPECT_LT(err, cone / 2);  // 0.0108 against 0.0363 measured: highlights, penumbras, silhouettes refined
  EXPECT_EQ(hybrid.hybrid.marked_by[3], 0u) << "no checks";
  EXPECT_GT(hybrid.hybrid.marked_by[6], 0u) << "highlights narrower than the footprint's turn";
}

}  // namespace
}  // namespace ct
