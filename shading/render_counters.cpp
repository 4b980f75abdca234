#include "shading/render_counters.h"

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

}  // namespace ct
