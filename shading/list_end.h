// The end of a cone's hit list, as hits arrive front to back by their nearer depth bounds:
// once K hits that are entries of the list on their own lie in front of a candidate, the
// candidate cannot enter the list of K, and the cone may skip its in/out test and
// coverage (the paper keeps the K closest objects; a wide cone over a dense scene holds
// hundreds). The list is then exactly the one built from every hit (build_hit_list).
//
// Standalone hits are those build_hit_list never merges (spheres, planes, polygons of no
// plane group and, when surfaces merge, of no surface): each is an entry of its own at its
// own depth, so K of them nearer than depth d put K entries before anything beyond d.
//
// A candidate beyond the K-th standalone hit is skipped unless it could merge into a hit
// found so far (mergeable). Why that is exact:
//  - any hit nearer than the K-th has a nearer bound below it, so it was found before
//    this candidate; none merges with the candidate, so whatever entry the candidate would
//    start or join begins with a piece beyond the K-th, and a merged entry's depth never
//    moves before its first (nearest) piece's (coplanar merges average depths, surface
//    merges take a later piece's);
//  - leaving it out changes no entry in front: build_hit_list offers each hit to the
//    kept entries nearest first, and those in front are offered it before any behind.
// So the first K entries, and hidden_after's end among them, are the same.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/plane_groups.h"
#include "core/scene.h"
#include "shading/composite.h"
#include "shading/merge_index.h"

namespace ct {

// A primitive whose hits build_hit_list never merges with any other.
inline bool is_standalone(const Scene& scene, uint32_t prim, bool merge_surfaces) {
  return plane_group_of(scene, prim) == kNoPlaneGroup && (!merge_surfaces || surface_of(scene, prim) == kNoSurface);
}

class ListEnd {
 public:
  // Starts a cone's list of `k` (1..kMaxHitList) entries.
  void reset(int k, bool merge_surfaces);
  // A hit the cone found (also appended to the `all` later passed to skips).
  void add(const Scene& scene, const ConeHit& hit) {
    if (is_standalone(scene, hit.prim, merge_surfaces_)) add_standalone(hit.depth);
  }
  // The K-th standalone hit's depth (infinite before there are K): nothing that merges
  // with no hit found so far and lies beyond it can enter the list.
  double depth() const { return count_ == k_ ? depths_[k_ - 1] : INFINITY; }
  // Whether a candidate with nearer depth bound `near` can be left out, given `all`, the
  // hits found so far, and `merges`, their index. Inline up to the first test, which most
  // cones never pass.
  bool skips(const Scene& scene, const std::vector<ConeHit>& all, MergeIndex& merges, uint32_t prim, double near) {
    return count_ == k_ && near > depths_[k_ - 1] && skips_beyond(scene, all, merges, prim);
  }

 private:
  int k_ = 1;
  bool merge_surfaces_ = true;
  double depths_[kMaxHitList];  // the K nearest standalone hits' depths, in order
  int count_ = 0;
  void add_standalone(double depth);
  bool skips_beyond(const Scene& scene, const std::vector<ConeHit>& all, MergeIndex& merges, uint32_t prim) const;
};

}  // namespace ct
