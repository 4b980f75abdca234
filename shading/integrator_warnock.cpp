// Cone mode through the Warnock driver: block cones prune the candidate lists, pixels run
// the exact tests on what they inherit, background blocks trace no pixel cone at all.
// Asked for by name (--driver warnock), the film gains a "warnock.depth" AOV: the recursion
// depth at which each pixel's block stopped (a picture of the subdivision). Chosen by
// --driver auto it does not: a render's channels do not depend on that choice.
#include "accel/warnock.h"
#include "shading/cone_renderer.h"
#include "shading/integrator.h"
#include "shading/tile_loop.h"

namespace ct {

RenderResult render_warnock(const RenderSetup& setup, Progress* progress) {
  const ConeRenderer renderer(setup);
  TileLoop loop(setup, progress);
  Film& film = loop.film();
  const int depth_channel = setup.options.driver == Driver::warnock ? film.add_channel("warnock.depth") : -1;
  const WarnockDriver driver(setup.scene, setup.accel, setup.camera, setup.options.warnock_options);
  WarnockCounters warnock;
  loop.run([&] {
    warnock = driver.run([&](const WarnockBlock& b) {
      if (!loop.render_block(renderer, {b.x0, b.y0, b.x1, b.y1, &b.candidates}) || depth_channel < 0) return;
      for (int y = b.y0; y < b.y1; ++y)
        for (int x = b.x0; x < b.x1; ++x) film.pixel(x, y)[depth_channel] = static_cast<float>(b.depth);
    });
  });
  RenderResult result = loop.finish();
  result.warnock = warnock;
  result.driver.driver = Driver::warnock;
  // The block level's tests count with everything else (DESIGN.md: every test counts).
  ConeCounters& block = result.counters.of(ConeKind::block);
  block.cones = warnock.blocks;
  block.candidates = warnock.block_inout_tests;
  block.inout_tests = warnock.block_inout_tests;
  block.coverage_evals = warnock.block_coverage_evals;
  return result;
}

}  // namespace ct
