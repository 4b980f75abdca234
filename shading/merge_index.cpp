#include "shading/merge_index.h"

#include <algorithm>

#include "core/plane_groups.h"

namespace ct {

void MergeIndex::add_keys(const Scene& scene, uint32_t prim) {
  if (const uint32_t g = plane_group_of(scene, prim); g != kNoPlaneGroup) groups_.push_back(g);
  if (const uint32_t s = surface_of(scene, prim); merge_surfaces_ && s != kNoSurface) surfaces_.push_back(s);
}

bool MergeIndex::shares_key(const Scene& scene, const std::vector<ConeHit>& all, uint32_t prim) {
  if (!ready_) {
    groups_.clear();
    surfaces_.clear();
    for (const ConeHit& h : all) add_keys(scene, h.prim);
    ready_ = true;
  }
  const uint32_t g = plane_group_of(scene, prim);
  const uint32_t s = merge_surfaces_ ? surface_of(scene, prim) : kNoSurface;
  const bool group_hit = g != kNoPlaneGroup && std::find(groups_.begin(), groups_.end(), g) != groups_.end();
  const bool surface_hit = s != kNoSurface && std::find(surfaces_.begin(), surfaces_.end(), s) != surfaces_.end();
  return group_hit || surface_hit;
}

}  // namespace ct
