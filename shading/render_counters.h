// What a render counts, summed over its threads: the work of each cone kind (ConeCounters,
// DESIGN.md's definitions), rays, and what the hit lists merged and skipped.
#pragma once

#include <cstdint>

#include "core/geometry/cone_hit.h"

namespace ct {

struct RenderCounters {
  ConeCounters cones[static_cast<int>(ConeKind::count)];
  uint64_t primary_rays = 0, shadow_rays = 0, ray_tests = 0, ray_hits = 0;
  uint64_t hitlist_overflows = 0;  // cones with more hits than K, or candidates behind_list_end
  uint64_t behind_list_end = 0;    // candidates skipped behind K nearer standalone hits
  uint64_t merged_hits = 0;        // coplanar abutting hits merged into one
  uint64_t surface_merged_hits = 0;  // facets merged into another of their cylinder's hit
  uint64_t hidden_back_facets = 0;   // candidates skipped as back facets their own cylinder hides
  uint64_t depth_first_repeats = 0;  // cones whose depth-first culling had to run again
  RenderCounters& operator+=(const RenderCounters& o);
  ConeCounters total() const;
  ConeCounters& of(ConeKind k) { return cones[static_cast<int>(k)]; }
  const ConeCounters& of(ConeKind k) const { return cones[static_cast<int>(k)]; }
};

}  // namespace ct
