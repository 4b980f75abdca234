// Cone mode through the Warnock driver: block cones prune the candidate lists, pixels run
// the exact tests on what they inherit, background blocks trace no pixel cone at all.
// The film gains a "warnock.depth" AOV: the recursion depth at which each pixel's block
// stopped (a picture of the subdivision).
#include <atomic>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>

#include "shading/cone_renderer.h"
#include "shading/integrator.h"

namespace ct {

RenderResult render_warnock(const Scene& scene, const Accel& accel, const RenderOptions& o, Progress* progress) {
  const Camera camera = make_camera(scene, o);
  const ConeRenderer renderer(scene, accel, camera, o);
  RenderResult result{Film(camera.width(), camera.height()), {}, {}, 0};
  Film& film = result.film;
  const int depth_channel = film.add_channel("warnock.depth");
  tbb::enumerable_thread_specific<RenderCounters> counters;
  const WarnockDriver driver(scene, accel, camera, o.warnock_options);
  const PixelResult bg = renderer.background();
  std::atomic<uint64_t> pixels_done{0};

  const Stopwatch clock;
  const int threads = o.threads > 0 ? o.threads : tbb::task_arena::automatic;
  tbb::task_arena arena(threads);
  arena.execute([&] {
    result.warnock = driver.run([&](const WarnockBlock& b) {
      if (cancelled(o)) return;
      RenderCounters& local = counters.local();
      for (int y = b.y0; y < b.y1; ++y)
        for (int x = b.x0; x < b.x1; ++x) {
          store_pixel(film, x, y, b.candidates.empty() ? bg : renderer.render_pixel_from(x, y, b.candidates, local, nullptr));
          film.pixel(x, y)[depth_channel] = static_cast<float>(b.depth);
        }
      pixels_done += static_cast<uint64_t>(b.x1 - b.x0) * (b.y1 - b.y0);
      if (progress) progress->advance(static_cast<uint64_t>(b.x1 - b.x0) * (b.y1 - b.y0));
    });
  });
  result.render_s = clock.seconds();
  result.pixels_done = pixels_done;
  for (const RenderCounters& c : counters) result.counters += c;
  // The block level's tests count with everything else (DESIGN.md: every test counts).
  ConeCounters& block = result.counters.of(ConeKind::block);
  block.cones = result.warnock.blocks;
  block.candidates = result.warnock.block_inout_tests;
  block.inout_tests = result.warnock.block_inout_tests;
  block.coverage_evals = result.warnock.block_coverage_evals;
  return result;
}

}  // namespace ct
