#include "shading/list_end.h"

#include <algorithm>

namespace ct {

void ListEnd::reset(int k, bool merge_surfaces) {
  k_ = std::clamp(k, 1, kMaxHitList);
  merge_surfaces_ = merge_surfaces;
  count_ = 0;
}

void ListEnd::add_standalone(double depth) {
  // Insertion into the K nearest so far.
  if (count_ == k_ && !(depth < depths_[k_ - 1])) return;
  int i = std::min(count_, k_ - 1);
  for (; i > 0 && depths_[i - 1] > depth; --i) depths_[i] = depths_[i - 1];
  depths_[i] = depth;
  count_ = std::min(count_ + 1, k_);
}

bool ListEnd::skips_beyond(const Scene& scene, const std::vector<ConeHit>& all, MergeIndex& merges,
                           uint32_t prim) const {
  if (is_standalone(scene, prim, merge_surfaces_)) return true;
  if (!merges.shares_key(scene, all, prim)) return true;
  for (const ConeHit& h : all)
    if (mergeable(scene, h, prim, merge_surfaces_)) return false;
  return true;
}

}  // namespace ct
