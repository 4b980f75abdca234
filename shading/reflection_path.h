// Whether a hit's mirror reflection is followed, the same rule in cone and ray mode so that
// both trace the same paths: the material reflects, the path is less than --bounces deep,
// and the product of the reflectances along it stays at or above --min-contribution.
#pragma once

#include "core/scene.h"
#include "shading/render_counters.h"
#include "shading/render_options.h"

namespace ct {

// The path's weight past this reflection (`weight` times the material's reflect), or 0
// where it is not followed (counted when a limit stops it).
inline double reflection_path(const Material& m, const RenderOptions& o, int depth, double weight,
                              RenderCounters& counters) {
  if (!(m.reflect > 0) || o.bounces == 0) return 0;
  if (depth >= o.bounces) {
    ++counters.reflections_at_depth_limit;
    return 0;
  }
  const double path = weight * m.reflect;
  if (path < o.min_contribution) {
    ++counters.reflections_below_contribution;
    return 0;
  }
  return path;
}

}  // namespace ct
