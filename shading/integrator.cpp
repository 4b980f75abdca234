#include "shading/integrator.h"

#include <algorithm>
#include <bit>
#include <iomanip>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "shading/driver_choice.h"
#include "shading/hybrid.h"
#include "shading/pixel_renderer.h"
#include "shading/tile_loop.h"

namespace ct {

Camera make_camera(const Scene& scene, const RenderOptions& o) {
  return Camera(scene.camera, o.width, o.height, o.footprint);
}

void store_pixel(Film& film, int x, int y, const PixelResult& px) {
  float* f = film.pixel(x, y);
  f[kR] = static_cast<float>(px.rgb.x);
  f[kG] = static_cast<float>(px.rgb.y);
  f[kB] = static_cast<float>(px.rgb.z);
  f[kA] = static_cast<float>(px.alpha);
  f[kDepth] = static_cast<float>(px.depth);
  for (size_t i = 0; i < kConeWorkCounters.size(); ++i)
    f[kCandidates + i] = static_cast<float>(px.primary.*kConeWorkCounters[i].member);
}

RenderResult render_pixels(const RenderSetup& setup, Progress* progress) {
  const std::unique_ptr<PixelRenderer> renderer = make_pixel_renderer(setup);
  TileLoop loop(setup, progress);
  const int width = setup.camera.width(), height = setup.camera.height();
  const int ts = std::max(1, setup.options.tile_size);
  const int tiles_x = (width + ts - 1) / ts;
  const int tiles_y = (height + ts - 1) / ts;
  loop.run([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y, 1), [&](const tbb::blocked_range<int>& r) {
      for (int tile = r.begin(); tile != r.end(); ++tile) {
        const int x0 = (tile % tiles_x) * ts, y0 = (tile / tiles_x) * ts;
        if (!loop.render_block(*renderer, {x0, y0, std::min(x0 + ts, width), std::min(y0 + ts, height)})) return;
      }
    });
  });
  return loop.finish();
}

RenderResult render_cone_pass(const RenderSetup& setup, Progress* progress) {
  const DriverChoice choice = choose_driver(setup);
  RenderResult r = choice.driver == Driver::warnock ? render_warnock(setup, progress)
                                                    : render_pixels(setup, progress);
  r.driver = choice;
  return r;
}

RenderResult render(const RenderSetup& setup, Progress* progress) {
  if (setup.options.mode == RenderMode::hybrid) return render_hybrid(setup, progress);
  return render_cone_pass(setup, progress);
}

void trace_pixel(const RenderSetup& setup, int x, int y, std::ostream& out) {
  const std::unique_ptr<PixelRenderer> renderer = make_pixel_renderer(setup);
  const RenderOptions& o = setup.options;
  const Scene& scene = setup.scene;
  RenderScratch scratch;
  RenderCounters counters;
  PixelTrace trace;
  PixelResult px;
  renderer->render_run({y, x, x + 1}, scratch, counters, &px, &trace);
  out << std::setprecision(9);
  out << "pixel " << x << "," << y << " (" << name_of(o.mode) << " mode)\n";
  const Cone& c = trace.cone;
  out << "  cone: origin (" << c.origin.x << ", " << c.origin.y << ", " << c.origin.z << ") dir (" << c.dir.x << ", "
      << c.dir.y << ", " << c.dir.z << ") tan_spread " << c.tan_spread << " virtual_offset " << c.virtual_offset
      << " t_min " << c.t_min << "\n";
  const ConeCounters& pc = counters.of(ConeKind::primary);
  out << "  ";
  for (size_t i = 0; i < kConeWorkCounters.size(); ++i)
    out << (i ? ", " : "") << kConeWorkCounters[i].label << " " << pc.*kConeWorkCounters[i].member;
  out << " (kept " << trace.hits.size() << " of K=" << o.hitlist << ")\n";
  for (size_t i = 0; i < trace.hits.size(); ++i) {
    const ConeHit& h = trace.hits[i];
    const char* kind = scene.kind(h.prim) == PrimKind::sphere    ? "sphere"
                       : scene.kind(h.prim) == PrimKind::polygon ? "polygon"
                                                                 : "plane";
    out << "  hit " << i << ": " << kind << " #" << scene.local_index(h.prim) << " (" << scene.loc_of(h.prim).str()
        << ") depth " << h.depth << " coverage " << h.coverage << " mask " << std::popcount(h.mask) << "/64 weight "
        << trace.weights[i] << " colour (" << trace.colors[i].x << ", " << trace.colors[i].y << ", "
        << trace.colors[i].z << ")\n";
  }
  out << "  result: rgb (" << px.rgb.x << ", " << px.rgb.y << ", " << px.rgb.z << ") alpha " << px.alpha << " depth "
      << px.depth << "\n";
  // The cones its hits sent on, by kind (shadow, ambient, reflection, refraction).
  for (int k = 0; k < static_cast<int>(ConeKind::count); ++k) {
    const ConeKind kind = static_cast<ConeKind>(k);
    const ConeCounters& kc = counters.of(kind);
    if (kind == ConeKind::primary || kc.cones == 0) continue;
    out << "  " << cone_kind_name(kind) << " cones " << kc.cones;
    for (const Counter<ConeCounters>& f : kConeWorkCounters) out << ", " << f.label << " " << kc.*f.member;
    out << "\n";
  }
  out << "  shadow rays " << counters.shadow_rays << ", bounce rays " << counters.bounce_rays << ", ray tests "
      << counters.ray_tests << "\n";
}

}  // namespace ct
