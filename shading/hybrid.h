// Hybrid mode (--mode hybrid): one cone per pixel, then rays only where the cone's own
// indicators say it may be wrong. The cone pass marks each pixel with what it was unsure
// of (UnsureBit, the film's "hybrid.unsure" channel); each marked pixel gets a first batch
// of ray mode's rays over the same footprint. Where the cone agrees with them, and they
// with each other, within an even share of the error --target-error allows (a relative
// RMSE E over P pixels of mean m allows a squared error of E^2 m^2 P in all, if the
// unmarked pixels are right), the cone stands. The other pixels then take batches of
// twice as many rays each, laid out anew, until each has the share of the rays that meets
// the allowance with the fewest rays in all: in proportion to its rays' standard deviation
// (re-estimated after each batch), or until a batch reached --hybrid-max-spp. The mean of
// all a pixel's rays replaces its cone; the film's "hybrid.rays" channel holds how many.
#pragma once

#include <cstdint>
#include <memory>

#include "core/util/progress.h"
#include "shading/render_result.h"
#include "shading/render_setup.h"

namespace ct {

// The cone pass (per pixel or Warnock, as the options say) and the refinement. `progress`
// (may be null) counts the cone pass's pixels.
RenderResult render_hybrid(const RenderSetup& setup, Progress* progress);

// Ray mode's pixel at `spp` rays, and the squared error of its colour estimated from the
// difference of its even and odd samples (mean over R, G, B). Batch 0 is ray mode's own
// pixel; each other batch lays its rays out turned against it.
class RaySampler {
 public:
  virtual ~RaySampler() = default;
  virtual PixelResult sample(int x, int y, int spp, RenderCounters& counters, double* error2, int batch) const = 0;
};
std::unique_ptr<RaySampler> make_ray_sampler(const RenderSetup& setup);

}  // namespace ct
