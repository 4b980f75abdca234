#include "shading/tile_loop.h"

namespace ct {

TileLoop::TileLoop(const RenderSetup& setup, Progress* progress)
    : setup_(setup), progress_(progress), film_(setup.camera.width(), setup.camera.height()),
      arena_(setup.options.threads > 0 ? setup.options.threads : tbb::task_arena::automatic) {}

bool TileLoop::render_block(const PixelRenderer& renderer, const PixelBlock& b) {
  if (cancelled(setup_.options)) return false;
  Worker& w = workers_.local();
  w.row.resize(static_cast<size_t>(b.x1 - b.x0));
  for (int y = b.y0; y < b.y1; ++y) {
    const PixelRun run{y, b.x0, b.x1, w.last_x == b.x0 - 1 && w.last_y == y, y > b.y0, b.inherited};
    renderer.render_run(run, w.scratch, w.counters, w.row.data(), nullptr);
    for (int x = b.x0; x < b.x1; ++x) store_pixel(film_, x, y, w.row[x - b.x0]);
    w.last_x = b.x1 - 1;
    w.last_y = y;
  }
  const uint64_t pixels = static_cast<uint64_t>(b.x1 - b.x0) * (b.y1 - b.y0);
  pixels_done_ += pixels;
  if (progress_) progress_->advance(pixels);
  return true;
}

RenderResult TileLoop::finish() {
  RenderResult result{std::move(film_), {}, {}, render_s_, pixels_done_};
  for (const Worker& w : workers_) result.counters += w.counters;
  return result;
}

}  // namespace ct
