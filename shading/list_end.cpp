#include "shading/list_end.h"

#include <algorithm>

namespace ct {

void ListEnd::reset(int k, bool merge_surfaces) {
  k_ = std::clamp(k, 1, kMaxHitList);
  merge_surfaces_ = merge_surfaces;
  count_ = 0;
  keys_ready_ = false;
}

void ListEnd::add_keys(const Scene& scene, uint32_t prim) {
  if (const uint32_t g = plane_group_of(scene, prim); g != kNoPlaneGroup) groups_.push_back(g);
  if (const uint32_t s = surface_of(scene, prim); merge_surfaces_ && s != kNoSurface) surfaces_.push_back(s);
}

void ListEnd::add_standalone(double depth) {
  // Insertion into the K nearest so far.
  if (count_ == k_ && !(depth < depths_[k_ - 1])) return;
  int i = std::min(count_, k_ - 1);
  for (; i > 0 && depths_[i - 1] > depth; --i) depths_[i] = depths_[i - 1];
  depths_[i] = depth;
  count_ = std::min(count_ + 1, k_);
}

bool ListEnd::skips_beyond(const Scene& scene, const std::vector<ConeHit>& all, uint32_t prim) {
  if (is_standalone(scene, prim, merge_surfaces_)) return true;
  if (!keys_ready_) {
    groups_.clear();
    surfaces_.clear();
    for (const ConeHit& h : all) add_keys(scene, h.prim);
    keys_ready_ = true;
  }
  const uint32_t g = plane_group_of(scene, prim);
  const uint32_t s = merge_surfaces_ ? surface_of(scene, prim) : kNoSurface;
  const bool group_hit = g != kNoPlaneGroup && std::find(groups_.begin(), groups_.end(), g) != groups_.end();
  const bool surface_hit = s != kNoSurface && std::find(surfaces_.begin(), surfaces_.end(), s) != surfaces_.end();
  if (!group_hit && !surface_hit) return true;
  for (const ConeHit& h : all)
    if (mergeable(scene, h, prim, merge_surfaces_)) return false;
  return true;
}

}  // namespace ct
