#include "shading/driver_choice.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>

#include "accel/warnock.h"
#include "core/util/stats.h"
#include "shading/render_setup.h"

namespace ct {

// Measured with defaults (shadow cones, --accel auto) at 129x129 to 513x513 (driver_table.py
// in tools/bench): where Warnock's lists were a fraction of per-pixel culling's (scenes of a few
// large primitives under brute force: 0.05-0.23), Warnock took 0.49-1.07 of the time; on
// SPD's meshes (2.1-5.5) 0.82-1.15, shadow cones' share of the time the same on both.
const double kWarnockMaxListRatio = 1.0;

namespace {

struct ListEstimate {
  double warnock = 0, pixels = 0;  // candidates per sampled pixel
  uint64_t samples = 0;
};

// Both lists for the pixels of a regular grid: per-pixel culling's, the
// accelerator's candidates for the pixel's cone over its whole depth; Warnock's, those of
// the leaf block holding the pixel that its block cone may touch, as the recursion would
// hand them down (its early stops aside: a background block's list is empty here too, an
// opaque cover would have shrunk its list to one). A leaf is counted once per sample in it.
ListEstimate estimate_lists(const RenderSetup& setup) {
  const Scene& scene = setup.scene;
  const Accel& accel = setup.accel;
  const Camera& camera = setup.camera;
  const WarnockDriver warnock(scene, accel, camera, setup.options.warnock_options);
  const int w = camera.width(), h = camera.height();
  // About one pixel in 16 (one per 4x4 leaf block), at most 1,024: the choices measured sat
  // far apart (lists 0.05-0.23 and 2.1-5.5 times per-pixel culling's) and the estimate took
  // 3-11% of the render on SPD's rings, mount and tetra at 129x129 with 4,096 samples.
  const double samples = std::clamp(double(w) * h / 16, 1.0, 1024.0);
  const int stride = std::max(1, static_cast<int>(std::lround(std::sqrt(double(w) * h / samples))));
  std::map<std::array<int, 4>, uint64_t> leaf_lists;  // samples share leaves when the stride is small
  uint64_t pixel_total = 0, warnock_total = 0, n = 0;
  ConeCounters counters;
  for (int y = stride / 2; y < h; y += stride)
    for (int x = stride / 2; x < w; x += stride) {
      auto count_pixel = [&](uint32_t) { ++pixel_total; };
      accel.cone_candidates(ConeFrame::from(camera.primary_cone(x, y)), ConeKind::primary, CandidateSink(count_pixel),
                            counters);
      const std::array<int, 4> leaf = warnock.leaf_block_of(x, y);
      const auto inserted = leaf_lists.try_emplace(leaf, 0);
      uint64_t& leaf_list = inserted.first->second;
      if (inserted.second) {
        const ConeFrame block = ConeFrame::from(camera.block_cone(leaf[0], leaf[1], leaf[2], leaf[3]));
        auto count_leaf = [&](uint32_t p) { leaf_list += cone_may_touch(scene, block, p) ? 1 : 0; };
        accel.cone_candidates(block, ConeKind::block, CandidateSink(count_leaf), counters);
      }
      warnock_total += leaf_list;
      ++n;
    }
  ListEstimate e;
  e.samples = n;
  if (n) e.pixels = double(pixel_total) / n, e.warnock = double(warnock_total) / n;
  return e;
}

}  // namespace

DriverChoice choose_driver(const RenderSetup& setup) {
  const RenderOptions& o = setup.options;
  if (o.mode == RenderMode::ray) return {Driver::pixels, "ray mode renders per pixel"};
  if (o.driver != Driver::automatic) return {o.driver, "asked for"};
  DriverChoice c;
  Stopwatch clock;
  const ListEstimate e = estimate_lists(setup);
  c.warnock_candidates_per_pixel = e.warnock;
  c.pixel_candidates_per_pixel = e.pixels;
  c.sampled_pixels = e.samples;
  c.seconds = clock.seconds();
  const bool warnock = c.warnock_candidates_per_pixel <= kWarnockMaxListRatio * c.pixel_candidates_per_pixel;
  c.driver = warnock ? Driver::warnock : Driver::pixels;
  char why[200];
  std::snprintf(why, sizeof why, "Warnock's lists hand a pixel %.3g candidates, per-pixel culling %.3g: %s %.1fx",
                c.warnock_candidates_per_pixel, c.pixel_candidates_per_pixel, warnock ? "at most" : "more than",
                kWarnockMaxListRatio);
  c.why = why;
  return c;
}

}  // namespace ct
