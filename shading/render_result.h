// What a render produces (the film, the counters), what one pixel produces, and how one
// pixel was made (--pixel).
#pragma once

#include <cstdint>
#include <vector>

#include "accel/warnock.h"
#include "core/cone.h"
#include "core/deep_image.h"
#include "core/film.h"
#include "core/geometry/cone_hit.h"
#include "shading/driver_choice.h"
#include "shading/hybrid_counters.h"
#include "shading/render_counters.h"

namespace ct {

struct RenderResult {
  Film film;
  RenderCounters counters;
  WarnockCounters warnock;  // zero unless rendered by render_warnock
  HybridCounters hybrid;    // zero unless rendered by render_hybrid
  DeepImage deep;           // empty unless RenderOptions::deep
  double render_s = 0;
  uint64_t pixels_done = 0;  // width * height unless RenderOptions::cancel stopped it
  DriverChoice driver;       // which driver rendered it (render_cone_pass), and why
};

// What one pixel produced (and, for --pixel, how).
struct PixelResult {
  Vec3 rgb;
  double alpha = 0;
  double depth = 0;
  ConeCounters primary;  // this pixel's primary cone work, for the count AOVs
  uint32_t unsure = 0;   // hybrid mode: what the cone was unsure of (UnsureBit)
};

struct PixelTrace {
  Cone cone;
  std::vector<ConeHit> hits;    // the hit list, front to back
  std::vector<double> weights;  // visible weight of each
  std::vector<Vec3> colors;     // shaded colour of each
  uint64_t hits_total = 0;      // hits before truncation to K
  // Empties the lists for the next pixel, keeping their memory.
  void clear() {
    hits.clear();
    weights.clear();
    colors.clear();
    hits_total = 0;
  }
};

// Writes one pixel's result (colour, alpha, depth, count AOVs) into the film.
void store_pixel(Film& film, int x, int y, const PixelResult& px);

}  // namespace ct
