// Deep output: a render's deep samples, written as a deep EXR and read back through
// OpenEXR, flatten front to back ("over", as compositors merge deep samples) into the flat
// EXR of the same render, read back through OpenImageIO: its RGB less the background's
// share, and its alpha.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "accel/accel.h"
#include "core/image_io/deep_exr.h"
#include "core/image_io/image_io.h"
#include "core/util/resource_limits.h"
#include "shading/deep_samples.h"
#include "shading/integrator.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("conetrace-deep-test-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}

int channel_of(const ImageData& img, const std::string& name) {
  const auto it = std::find(img.channel_names.begin(), img.channel_names.end(), name);
  EXPECT_NE(it, img.channel_names.end()) << name;
  return static_cast<int>(it - img.channel_names.begin());
}

struct FlattenError {
  double rgb = 0, alpha = 0;
  uint64_t samples = 0;
};

// Writes both EXRs, reads them back and flattens the deep one; also checks each pixel's
// samples: front to back, point samples, alpha in [0, 1], none where the flat alpha is 0.
FlattenError flatten_error(const RenderResult& r, const std::string& name) {
  const fs::path flat_path = scratch(name + ".exr"), deep_path = scratch(name + ".deep.exr");
  write_exr(flat_path.string(), r.film);
  write_deep_exr(deep_path.string(), r.deep);
  const ImageData flat = read_image(flat_path.string(), default_memory_limit());
  const DeepImage deep = read_deep_exr(deep_path.string());
  EXPECT_EQ(deep.width(), flat.width);
  EXPECT_EQ(deep.height(), flat.height);
  const int cr = channel_of(flat, "R"), ca = channel_of(flat, "A");
  const size_t nc = flat.channel_names.size();
  FlattenError e;
  for (int y = 0; y < deep.height(); ++y)
    for (int x = 0; x < deep.width(); ++x) {
      const float* f = &flat.pixels[(static_cast<size_t>(y) * flat.width + x) * nc];
      const DeepSample* s = deep.samples(x, y);
      const uint32_t n = deep.count(x, y);
      double rgb[3] = {0, 0, 0}, alpha = 0;
      for (uint32_t i = 0; i < n; ++i) {
        EXPECT_EQ(s[i].z, s[i].z_back);
        if (i > 0) {
          EXPECT_LE(s[i - 1].z, s[i].z) << "pixel " << x << "," << y;
        }
        EXPECT_GT(s[i].a, 0);
        EXPECT_LE(s[i].a, 1);
        const float c[3] = {s[i].r, s[i].g, s[i].b};
        for (int k = 0; k < 3; ++k) rgb[k] += (1 - alpha) * c[k];
        alpha += (1 - alpha) * s[i].a;
      }
      if (f[ca] == 0) {
        EXPECT_EQ(n, 0u) << "pixel " << x << "," << y;
      }
      if (n > 0) {
        EXPECT_EQ(s[0].z, f[channel_of(flat, "Z")]);
      }
      for (int k = 0; k < 3; ++k)
        e.rgb = std::max(e.rgb, std::fabs(rgb[k] - (f[cr + k] - deep.background[k] * (1 - f[ca]))));
      e.alpha = std::max(e.alpha, std::fabs(alpha - f[ca]));
      e.samples += n;
    }
  fs::remove(flat_path);
  fs::remove(deep_path);
  return e;
}

RenderOptions deep_options() {
  RenderOptions o;
  o.deep = true;
  return o;
}

TEST(RenderDeep, SixSpheresFlattenIntoTheFlatImage) {
  const Scene scene = load_scene(std::string(CT_SOURCE_DIR) + "/scenes/six_spheres.json");
  const std::unique_ptr<Accel> accel = make_brute_force_accel(scene);
  const RenderResult r = render_pixels({scene, *accel, deep_options()}, nullptr);
  ASSERT_FALSE(r.deep.empty());
  EXPECT_FLOAT_EQ(r.deep.background[0], static_cast<float>(scene.background.x));
  const FlattenError e = flatten_error(r, "six_spheres");
  std::printf("six_spheres: %llu samples, max |rgb error| %.3g, max |alpha error| %.3g\n",
              static_cast<unsigned long long>(e.samples), e.rgb, e.alpha);
  EXPECT_GT(e.samples, 0u);
  EXPECT_LE(e.rgb, 1e-4);
  EXPECT_LE(e.alpha, 1e-4);
}

// Spheres down to sub-pixel size, one partly hidden behind another, and a grid of abutting
// triangles: pixels partly covered, by one surface or by several.
Scene partial_coverage_scene() {
  Scene s = test::empty_scene(48, 10, 30);
  const double px = 2 * std::tan(M_PI / 12) / 48 * 10;
  const double radii[] = {0.3, 0.7, 1.5, 4.0};  // in pixels
  for (int i = 0; i < 4; ++i) test::add_sphere(s, {-2.0 + 1.2 * i, 1.3, 1}, radii[i] * px);
  test::add_sphere(s, {-0.4, -0.2, 0.5}, 0.9);
  test::add_sphere(s, {0.5, 0.3, -0.5}, 1.3);  // behind the one above, partly hidden by it
  test::add_triangle_grid(s, 4, 0.9, [](double x, double y) { return 0.3 * x * x - 2 + 0.2 * y; });
  s.finalize();
  return s;
}

TEST(RenderDeep, PartialCoverageFlattensIntoTheFlatImage) {
  const Scene scene = partial_coverage_scene();
  const std::unique_ptr<Accel> accel = make_brute_force_accel(scene);
  for (CompositeMethod m : {CompositeMethod::mask, CompositeMethod::scalar}) {
    RenderOptions o = deep_options();
    o.composite = m;
    const RenderResult r = render_pixels({scene, *accel, o}, nullptr);
    const FlattenError e = flatten_error(r, std::string("partial_") + name_of(m));
    std::printf("partial coverage (%s): %llu samples, max |rgb error| %.3g, max |alpha error| %.3g\n", name_of(m),
                static_cast<unsigned long long>(e.samples), e.rgb, e.alpha);
    EXPECT_GT(e.samples, static_cast<uint64_t>(r.film.width()));
    EXPECT_LE(e.rgb, 1e-4);
    EXPECT_LE(e.alpha, 1e-4);
  }
}

TEST(RenderDeep, WarnockGivesTheSameSamples) {
  const Scene scene = load_scene(std::string(CT_SOURCE_DIR) + "/scenes/six_spheres.json");
  const std::unique_ptr<Accel> accel = make_brute_force_accel(scene);
  RenderOptions o = deep_options();
  o.width = o.height = 128;
  const RenderResult pixels = render_pixels({scene, *accel, o}, nullptr);
  o.driver = Driver::warnock;
  const RenderResult warnock = render_warnock({scene, *accel, o}, nullptr);
  ASSERT_EQ(warnock.deep.counts(), pixels.deep.counts());
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x)
      for (uint32_t i = 0; i < pixels.deep.count(x, y); ++i) {
        const DeepSample& a = pixels.deep.samples(x, y)[i];
        const DeepSample& b = warnock.deep.samples(x, y)[i];
        EXPECT_TRUE(a.r == b.r && a.g == b.g && a.b == b.b && a.a == b.a && a.z == b.z) << x << "," << y;
      }
}

TEST(RenderDeep, NothingKeptUnlessAsked) {
  const Scene scene = partial_coverage_scene();
  const std::unique_ptr<Accel> accel = make_brute_force_accel(scene);
  EXPECT_TRUE(render_pixels({scene, *accel, RenderOptions{}}, nullptr).deep.empty());
}

// The alphas "over" needs: each sample hides its weight's share of what is left behind it.
TEST(DeepSamples, AlphaIsTheShareOfWhatLiesBehind) {
  PixelTrace t;
  t.hits.resize(4);
  for (int i = 0; i < 4; ++i) t.hits[i].depth = 1 + i;
  t.weights = {0.5, 0.0, 0.25, 0.25};  // the second hidden: no sample
  t.colors = {{1, 0, 0}, {9, 9, 9}, {0, 1, 0}, {0, 0, 1}};
  DeepSample s[4];
  ASSERT_EQ(deep_samples_of(t, s), 3u);
  EXPECT_FLOAT_EQ(s[0].a, 0.5f);
  EXPECT_FLOAT_EQ(s[1].a, 0.5f);  // 0.25 of the 0.5 left
  EXPECT_FLOAT_EQ(s[2].a, 1.0f);  // 0.25 of the 0.25 left
  EXPECT_FLOAT_EQ(s[1].g, 0.5f);  // premultiplied
  EXPECT_FLOAT_EQ(s[1].z, 3.0f);
  EXPECT_FLOAT_EQ(s[2].z_back, 4.0f);
}

}  // namespace
}  // namespace ct
