// The drivers: how a whole image, or one pixel, is rendered from a RenderSetup. Cone mode
// (one cone per pixel, the paper) and ray mode (N rays over the same footprint: the
// baseline and the reference) render per pixel; cone mode also through the Warnock
// driver; render() picks. Tiles render in parallel with TBB; every pixel
// depends only on its own coordinates, so images are bit-identical for any thread count.
#pragma once

#include <ostream>

#include "core/util/progress.h"
#include "shading/render_counters.h"
#include "shading/render_options.h"
#include "shading/render_result.h"
#include "shading/render_setup.h"

namespace ct {

// Renders the whole image tile by tile, each pixel culled on its own. `progress` may be null.
RenderResult render_pixels(const RenderSetup& setup, Progress* progress);

// Cone mode through the Warnock driver: block cones prune the candidate lists. `progress`
// may be null.
RenderResult render_warnock(const RenderSetup& setup, Progress* progress);

// Cone (or ray) mode through the driver the options ask for, Warnock's or per pixel, or
// the one choose_driver picks (shading/driver_choice.h); RenderResult::driver says which.
RenderResult render_cone_pass(const RenderSetup& setup, Progress* progress);

// The whole render the options ask for: hybrid mode's (shading/hybrid.h) or render_cone_pass.
RenderResult render(const RenderSetup& setup, Progress* progress);

// Renders one pixel and describes how (the CLI's --pixel x,y).
void trace_pixel(const RenderSetup& setup, int x, int y, std::ostream& out);

}  // namespace ct
