#include "shading/integrator.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <iomanip>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace ct {

RenderCounters& RenderCounters::operator+=(const RenderCounters& o) {
  for (int k = 0; k < static_cast<int>(ConeKind::count); ++k) cones[k] += o.cones[k];
  primary_rays += o.primary_rays;
  shadow_rays += o.shadow_rays;
  ray_tests += o.ray_tests;
  ray_hits += o.ray_hits;
  hitlist_overflows += o.hitlist_overflows;
  behind_list_end += o.behind_list_end;
  merged_hits += o.merged_hits;
  surface_merged_hits += o.surface_merged_hits;
  hidden_back_facets += o.hidden_back_facets;
  depth_first_repeats += o.depth_first_repeats;
  return *this;
}

ConeCounters RenderCounters::total() const {
  ConeCounters t;
  for (const ConeCounters& c : cones) t += c;
  return t;
}

Camera make_camera(const Scene& scene, const RenderOptions& o) {
  return Camera(scene.camera, o.width, o.height, o.footprint);
}

static std::unique_ptr<PixelRenderer> make_renderer(const Scene& scene, const Accel& accel,
                                                    const Camera& camera, const RenderOptions& o) {
  return o.mode == RenderMode::cone ? make_cone_renderer(scene, accel, camera, o)
                                    : make_ray_renderer(scene, accel, camera, o);
}

void store_pixel(Film& film, int x, int y, const PixelResult& px) {
  float* f = film.pixel(x, y);
  f[kR] = static_cast<float>(px.rgb.x);
  f[kG] = static_cast<float>(px.rgb.y);
  f[kB] = static_cast<float>(px.rgb.z);
  f[kA] = static_cast<float>(px.alpha);
  f[kDepth] = static_cast<float>(px.depth);
  f[kCandidates] = static_cast<float>(px.primary.candidates);
  f[kInoutTests] = static_cast<float>(px.primary.inout_tests);
  f[kCoverageEvals] = static_cast<float>(px.primary.coverage_evals);
  f[kHits] = static_cast<float>(px.primary.hits);
}

RenderResult render(const Scene& scene, const Accel& accel, const RenderOptions& o, Progress* progress) {
  if (o.warnock && o.mode == RenderMode::cone) return render_warnock(scene, accel, o, progress);
  const Camera camera = make_camera(scene, o);
  const std::unique_ptr<PixelRenderer> renderer = make_renderer(scene, accel, camera, o);
  RenderResult result{Film(camera.width(), camera.height()), {}, {}, 0};
  Film& film = result.film;
  const int ts = std::max(1, o.tile_size);
  const int tiles_x = (camera.width() + ts - 1) / ts;
  const int tiles_y = (camera.height() + ts - 1) / ts;
  tbb::enumerable_thread_specific<RenderCounters> counters;
  std::atomic<uint64_t> pixels_done{0};
  const Stopwatch clock;
  const int threads = o.threads > 0 ? o.threads : tbb::task_arena::automatic;
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y, 1), [&](const tbb::blocked_range<int>& r) {
      RenderCounters& local = counters.local();
      for (int tile = r.begin(); tile != r.end(); ++tile) {
        if (cancelled(o)) return;
        const int x0 = (tile % tiles_x) * ts, y0 = (tile / tiles_x) * ts;
        const int x1 = std::min(x0 + ts, camera.width()), y1 = std::min(y0 + ts, camera.height());
        for (int y = y0; y < y1; ++y)
          for (int x = x0; x < x1; ++x) {
            store_pixel(film, x, y, renderer->render_pixel(x, y, local, nullptr));
          }
        pixels_done += static_cast<uint64_t>(x1 - x0) * (y1 - y0);
        if (progress) progress->advance(static_cast<uint64_t>(x1 - x0) * (y1 - y0));
      }
    });
  });
  result.render_s = clock.seconds();
  result.pixels_done = pixels_done;
  for (const RenderCounters& c : counters) result.counters += c;
  return result;
}

void trace_pixel(const Scene& scene, const Accel& accel, const RenderOptions& o, int x, int y,
                 std::ostream& out) {
  const Camera camera = make_camera(scene, o);
  const std::unique_ptr<PixelRenderer> renderer = make_renderer(scene, accel, camera, o);
  RenderCounters counters;
  PixelTrace trace;
  const PixelResult px = renderer->render_pixel(x, y, counters, &trace);
  out << std::setprecision(9);
  out << "pixel " << x << "," << y << " (" << (o.mode == RenderMode::cone ? "cone" : "ray") << " mode)\n";
  const Cone& c = trace.cone;
  out << "  cone: origin (" << c.origin.x << ", " << c.origin.y << ", " << c.origin.z << ") dir ("
      << c.dir.x << ", " << c.dir.y << ", " << c.dir.z << ") tan_spread " << c.tan_spread
      << " virtual_offset " << c.virtual_offset << " t_min " << c.t_min << "\n";
  const ConeCounters& pc = counters.of(ConeKind::primary);
  out << "  candidates " << pc.candidates << ", in/out tests " << pc.inout_tests << ", coverage evals "
      << pc.coverage_evals << ", hits " << pc.hits << " (kept " << trace.hits.size() << " of K="
      << o.hitlist << ")\n";
  for (size_t i = 0; i < trace.hits.size(); ++i) {
    const ConeHit& h = trace.hits[i];
    const char* kind = scene.kind(h.prim) == PrimKind::sphere ? "sphere"
                       : scene.kind(h.prim) == PrimKind::polygon ? "polygon" : "plane";
    out << "  hit " << i << ": " << kind << " #" << scene.local_index(h.prim) << " ("
        << scene.loc_of(h.prim).str() << ") depth " << h.depth << " coverage " << h.coverage
        << " mask " << std::popcount(h.mask) << "/64 weight " << trace.weights[i] << " colour ("
        << trace.colors[i].x << ", " << trace.colors[i].y << ", " << trace.colors[i].z << ")\n";
  }
  out << "  result: rgb (" << px.rgb.x << ", " << px.rgb.y << ", " << px.rgb.z << ") alpha " << px.alpha
      << " depth " << px.depth << "\n";
  out << "  shadow rays " << counters.shadow_rays << ", ray tests " << counters.ray_tests << "\n";
}

}  // namespace ct
