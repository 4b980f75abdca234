// The plane groups and surfaces of a cone's hits so far: a candidate of neither merges
// with none of them (mergeable), which spares a pass over every hit, each reading its
// polygon. Both questions that ask whether a candidate beyond some depth still merges
// into a hit in front (ListEnd::skips_beyond, and the cutoff in ConeTracer) use it.
// Gathered from the hits the first time it is asked, then kept up as hits arrive.
#pragma once

#include <cstdint>
#include <vector>

#include "core/geometry/cone_hit.h"
#include "core/scene.h"

namespace ct {

class MergeIndex {
 public:
  // Starts a cone's index.
  void reset(bool merge_surfaces) {
    merge_surfaces_ = merge_surfaces;
    ready_ = false;
  }
  // A hit the cone found (also appended to the `all` later passed to shares_key).
  void add(const Scene& scene, const ConeHit& hit) {
    if (ready_) add_keys(scene, hit.prim);
  }
  // False when `prim` merges with none of `all`, the hits so far; true when it may.
  bool shares_key(const Scene& scene, const std::vector<ConeHit>& all, uint32_t prim);

 private:
  bool merge_surfaces_ = true;
  bool ready_ = false;
  std::vector<uint32_t> groups_, surfaces_;
  void add_keys(const Scene& scene, uint32_t prim);
};

}  // namespace ct
