// Renders an image row by row, each row one run through a PixelRenderer with a scratch of
// its own, keeping every pixel's trace: how the tests compare hit lists pixel by pixel.
// Each cone but the first of a row is predicted from its left neighbour, and packets from
// the row above, as in a tile.
#pragma once

#include <memory>
#include <vector>

#include "shading/pixel_renderer.h"

namespace ct::test {

class RowTraces {
 public:
  RowTraces(const Scene& scene, const Accel& accel, const RenderOptions& o)
      : setup_(scene, accel, o), renderer_(make_pixel_renderer(setup_)) {}

  // Row y's pixels and traces; `counters` gains their work.
  void render_row(int y, RenderCounters& counters) {
    const int width = setup_.camera.width();
    results_.assign(width, PixelResult{});
    traces_.assign(width, PixelTrace{});
    renderer_->render_run({y, 0, width, false, y > 0}, scratch_, counters, results_.data(), traces_.data());
  }
  const PixelResult& result(int x) const { return results_[x]; }
  const PixelTrace& trace(int x) const { return traces_[x]; }

 private:
  RenderSetup setup_;
  std::unique_ptr<PixelRenderer> renderer_;
  RenderScratch scratch_;
  std::vector<PixelResult> results_;
  std::vector<PixelTrace> traces_;
};

}  // namespace ct::test
