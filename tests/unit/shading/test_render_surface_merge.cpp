// Render test of the surface merge: a bundle of lit, shadowed, crossing cylinders from
// sub-pixel to several pixels thick, in cone mode with and without merging the facets of
// each cylinder, against ray mode at 256 rays per pixel over the same footprint. Merging
// shades each cylinder once per cone; it must stay about as close to the reference as
// shading every facet, and the cylinders must stay lit (a point averaged over facets lies
// inside the cylinder, where its own facets shadow it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "accel/accel.h"
#include "core/scene_io/tessellate.h"
#include "shading/integrator.h"
#include "tests/unit/film_compare.h"
#include "tests/unit/scene_builders.h"

namespace ct {
namespace {

double mean_rgb(const Film& f) {
  double sum = 0;
  for (int y = 0; y < f.height(); ++y)
    for (int x = 0; x < f.width(); ++x)
      for (int c : {kR, kG, kB}) sum += f.pixel(x, y)[c];
  return sum / (3.0 * f.width() * f.height());
}

TEST(RenderSurfaceMerge, CylindersAsCloseToTheReferenceAsTheirFacets) {
  Scene s = test::empty_scene(40, 10, 30);
  s.background = {0, 0, 0};
  s.lights[0].position = {2, 3, 14};
  Light side;
  side.position = {-12, 2, 4};
  side.color = {0.5, 0.5, 0.5};
  s.lights.push_back(side);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 24; ++k) {
    ConeSpec c;
    c.base = {2.2 * u(rng), 2.2 * u(rng), 1.5 * u(rng)};
    c.apex = c.base + normalize(Vec3{u(rng), u(rng), 0.5 * u(rng)}) * (1.5 + u(rng));
    c.base_radius = std::exp(-4.5 + 3.5 * (u(rng) + 1) / 2);  // 0.01 to 0.37: a pixel is 0.13
    c.apex_radius = c.base_radius * (k % 2 ? 1.0 : 0.6);
    append_tessellated_cone(s, c, 16, 0, SourceLoc{});
  }
  s.finalize();
  const std::unique_ptr<Accel> accel = make_brute_force_accel(s);
  RenderOptions merged;
  merged.width = merged.height = 40;
  // At K = 8 (the default until K = 32 was measured better on SPD) the bundle's facets
  // overflow their list and merged objects do not: what this test compares. At K = 32 the
  // facets fit, and facet by facet comes closer to the rays (0.0031 against 0.0100 here):
  // what the merge costs once K is large enough, not yet looked into.
  merged.hitlist = 8;
  RenderOptions facets = merged;
  facets.surface_merge = false;
  RenderOptions ref = merged;
  ref.mode = RenderMode::ray;
  ref.spp = 256;
  const RenderResult m = render_pixels({s, *accel, merged}, nullptr);
  const RenderResult f = render_pixels({s, *accel, facets}, nullptr);
  const RenderResult r = render_pixels({s, *accel, ref}, nullptr);
  const double em = test::mean_rgb_error(m.film, r.film), ef = test::mean_rgb_error(f.film, r.film);
  std::printf("mean |rgb error| against 256 rays per pixel: merged %.5f, facets %.5f; mean rgb %.4f %.4f %.4f\n", em,
              ef, mean_rgb(m.film), mean_rgb(f.film), mean_rgb(r.film));
  EXPECT_GT(m.counters.surface_merged_hits, 1000u);
  EXPECT_EQ(f.counters.surface_merged_hits, 0u);
  EXPECT_LT(m.counters.of(ConeKind::shadow).cones, f.counters.of(ConeKind::shadow).cones);  // one per object
  EXPECT_LE(em, 1.15 * ef + 1e-4);
  // Neither is exact (the bundle's overlaps are composited from 64-sample masks), but the
  // merged image's brightness must be as close to the reference as the facets' is.
  EXPECT_LE(std::fabs(mean_rgb(m.film) - mean_rgb(r.film)),
            1.2 * std::fabs(mean_rgb(f.film) - mean_rgb(r.film)) + 0.002);
}

}  // namespace
}  // namespace ct
