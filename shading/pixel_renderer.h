// How a driver's tile loop asks for pixels: runs of a row, left to right, each pixel
// handing on to the next what it settled (RenderScratch).
#pragma once

#include <memory>
#include <span>

#include "shading/render_result.h"
#include "shading/render_scratch.h"
#include "shading/render_setup.h"

namespace ct {

// Pixels [x0, x1) of row y, rendered in order by one thread. What the pixels this thread
// rendered before may lend it, the tile loop says.
struct PixelRun {
  int y, x0, x1;
  // The pixel left of x0 is the last one this thread rendered.
  bool after_left = false;
  // Row y - 1 over the same columns is the last run this thread rendered.
  bool below_previous = false;
  // Cone mode under the Warnock driver: the list every pixel tests instead of culling
  // (empty: the block is background, no cone is traced). Null: each pixel is culled.
  const std::span<const uint32_t>* inherited = nullptr;
};

class PixelRenderer {
 public:
  virtual ~PixelRenderer() = default;
  // Renders the run's pixels into out[0, x1 - x0) and, when `traces` is not null,
  // describes how into traces[0, x1 - x0).
  virtual void render_run(const PixelRun& run, RenderScratch& scratch, RenderCounters& counters, PixelResult* out,
                          PixelTrace* traces) const = 0;
};

// The renderer of the setup's mode (RenderOptions::mode).
std::unique_ptr<PixelRenderer> make_pixel_renderer(const RenderSetup& setup);
std::unique_ptr<PixelRenderer> make_ray_renderer(const RenderSetup& setup);

}  // namespace ct
