// Which driver renders cone mode's pixels when the options leave it to the renderer
// (--driver auto). Warnock's screen subdivision and per-pixel culling give the same image;
// what differs is how many candidates each hands a pixel's exact tests, and what finding
// them costs. Warnock finds a block's list once for all its pixels but hands every pixel
// the whole list; per-pixel culling pays a traversal of the accelerator per pixel and gets
// little more than what its cone touches. So the choice estimates both lists' lengths on a
// sample of pixels (at most 1,024: milliseconds) and takes Warnock only where its lists
// are no longer than per-pixel culling's.
#pragma once

#include <string>

#include "shading/render_options.h"

namespace ct {

struct RenderSetup;

struct DriverChoice {
  Driver driver = Driver::pixels;  // never `automatic`
  std::string why;
  // The estimates behind an automatic choice (0 when the options named the driver).
  double warnock_candidates_per_pixel = 0;  // means over the sampled pixels (background
  double pixel_candidates_per_pixel = 0;    // included)
  uint64_t sampled_pixels = 0;
  double seconds = 0;  // what estimating took
};

// Warnock is chosen when its lists are at most this many times as long as per-pixel
// culling's (measured: see the definition).
extern const double kWarnockMaxListRatio;

// The driver for `setup` (ray mode: per pixel; a driver the options name: that one).
DriverChoice choose_driver(const RenderSetup& setup);

}  // namespace ct
