#include "shading/tile_loop.h"

#include "shading/deep_samples.h"

namespace ct {

TileLoop::TileLoop(const RenderSetup& setup, Progress* progress)
    : setup_(setup), progress_(progress), film_(setup.camera.width(), setup.camera.height()),
      arena_(setup.options.threads > 0 ? setup.options.threads : tbb::task_arena::automatic) {
  if (setup.options.mode == RenderMode::hybrid) {
    // What each cone was unsure of, and the rays the refinement spent there (0: none).
    unsure_channel_ = film_.add_channel("hybrid.unsure");
    film_.add_channel("hybrid.rays");
  }
  if (setup.options.deep) {
    deep_ = DeepImage(setup.camera.width(), setup.camera.height());
    deep_.background[0] = static_cast<float>(setup.scene.background.x);
    deep_.background[1] = static_cast<float>(setup.scene.background.y);
    deep_.background[2] = static_cast<float>(setup.scene.background.z);
  }
}

bool TileLoop::render_block(const PixelRenderer& renderer, const PixelBlock& b) {
  if (cancelled(setup_.options)) return false;
  Worker& w = workers_.local();
  w.row.resize(static_cast<size_t>(b.x1 - b.x0));
  const bool deep = !deep_.empty();
  if (deep) w.traces.resize(w.row.size());
  for (int y = b.y0; y < b.y1; ++y) {
    const PixelRun run{y, b.x0, b.x1, w.last_x == b.x0 - 1 && w.last_y == y, y > b.y0, b.inherited};
    if (deep)
      for (PixelTrace& t : w.traces) t.clear();
    renderer.render_run(run, w.scratch, w.counters, w.row.data(), deep ? w.traces.data() : nullptr);
    for (int x = b.x0; x < b.x1; ++x) store_pixel(film_, x, y, w.row[x - b.x0]);
    if (unsure_channel_ >= 0)
      for (int x = b.x0; x < b.x1; ++x)
        film_.pixel(x, y)[unsure_channel_] = static_cast<float>(w.row[x - b.x0].unsure);
    if (deep) keep_deep_samples(w, y, b.x0, b.x1);
    w.last_x = b.x1 - 1;
    w.last_y = y;
  }
  const uint64_t pixels = static_cast<uint64_t>(b.x1 - b.x0) * (b.y1 - b.y0);
  pixels_done_ += pixels;
  if (progress_) progress_->advance(pixels);
  return true;
}

void TileLoop::keep_deep_samples(Worker& w, int y, int x0, int x1) {
  for (int x = x0; x < x1; ++x) {
    const PixelTrace& t = w.traces[x - x0];
    if (t.hits.empty()) continue;
    DeepSample* first = w.deep.allocate(t.hits.size());
    const uint32_t n = deep_samples_of(t, first);
    if (n > 0) deep_.set_pixel(x, y, first, n);
  }
}

RenderResult TileLoop::finish() {
  RenderResult result{std::move(film_), {}, {}, {}, std::move(deep_), render_s_, pixels_done_, {}};
  for (Worker& w : workers_) {
    result.counters += w.counters;
    const size_t bytes = w.deep.bytes();
    result.deep.adopt(w.deep.release_chunks(), bytes);
  }
  return result;
}

}  // namespace ct
