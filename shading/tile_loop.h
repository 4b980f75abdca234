// The loop both drivers share: worker threads in an arena of RenderOptions::threads, each
// with its own counters and scratch (all the per-thread state of a render); blocks of
// pixels (tiles, or Warnock's leaf blocks) rendered row by row, each row one run, into the
// film; cancellation polled per block; pixels done and progress counted per block; the
// counters summed once at the end. With RenderOptions::deep, each run is also traced
// (PixelTrace) and its pixels' deep samples kept in the worker's arena.
#pragma once

#include <atomic>
#include <cstdint>
#include <span>
#include <vector>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>

#include "core/deep_image.h"
#include "core/film.h"
#include "core/util/progress.h"
#include "core/util/stats.h"
#include "shading/pixel_renderer.h"

namespace ct {

// Pixels [x0, x1) x [y0, y1), culled per pixel, or testing an inherited list (PixelRun).
struct PixelBlock {
  int x0, y0, x1, y1;
  const std::span<const uint32_t>* inherited = nullptr;
};

class TileLoop {
 public:
  // `progress` may be null.
  TileLoop(const RenderSetup& setup, Progress* progress);

  Film& film() { return film_; }
  // Runs `schedule` in the arena, timed; it calls render_block from any of the workers.
  template <class Schedule>
  void run(Schedule&& schedule) {
    const Stopwatch clock;
    arena_.execute(schedule);
    render_s_ = clock.seconds();
  }
  // Renders the block through `renderer`, unless the render is cancelled: false then.
  bool render_block(const PixelRenderer& renderer, const PixelBlock& block);
  // The film, the counters of every worker summed, the time, the pixels done and the
  // deep samples.
  RenderResult finish();

 private:
  struct Worker {
    RenderCounters counters;
    RenderScratch scratch;
    std::vector<PixelResult> row;
    int last_x = -2, last_y = -2;  // the last pixel this worker rendered
    // Deep output only: how each pixel of the run was made, and where its samples go.
    std::vector<PixelTrace> traces;
    DeepSampleArena deep;
  };
  void keep_deep_samples(Worker& w, int y, int x0, int x1);
  const RenderSetup& setup_;
  Progress* progress_;
  Film film_;
  DeepImage deep_;           // empty unless RenderOptions::deep
  int unsure_channel_ = -1;  // hybrid mode: the film's "hybrid.unsure" channel
  tbb::task_arena arena_;
  tbb::enumerable_thread_specific<Worker> workers_;
  std::atomic<uint64_t> pixels_done_{0};
  double render_s_ = 0;
};

}  // namespace ct
