// The hit list (the K closest hits of one cone) and its front-to-back compositing.
//
// The paper composites by scalar coverage: each hit contributes its coverage times what
// is left uncovered. That is right for overlapping surfaces but leaks at abutting ones:
// two triangles sharing an edge each cover half and leave a quarter of background. With
// masks, each hit contributes its analytic coverage times the fraction of its own sample
// points that no nearer hit has covered: exact for one primitive alone, crack-free for
// abutting ones, and a 64-sample estimate only where surfaces truly overlap.
#pragma once

#include <array>
#include <vector>

#include "core/enum_names.h"
#include "core/geometry/cone_hit.h"
#include "core/limits.h"
#include "core/plane_groups.h"
#include "core/scene.h"

namespace ct {

enum class CompositeMethod { mask, scalar };
inline constexpr EnumName<CompositeMethod> kCompositeNames[] = {{CompositeMethod::mask, "mask",
                                                                 "per-hit coverage masks, no cracks"},
                                                                {CompositeMethod::scalar, "scalar", "the paper's"}};
constexpr std::span<const EnumName<CompositeMethod>> enum_names(CompositeMethod) { return kCompositeNames; }

class HitList {
 public:
  explicit HitList(int capacity) : capacity_(capacity) {}
  void clear() { size_ = 0; }
  // Empties the list for reuse with another capacity: constructing one initializes all
  // kMaxHitList slots (5.6 KB), too much to do per cone.
  void reset(int capacity) {
    capacity_ = capacity;
    size_ = 0;
  }
  // Keeps the `capacity` closest hits by depth (ties by primitive id, for determinism).
  void insert(const ConeHit& hit);
  // Replaces the list with n hits already in depth order (n <= capacity).
  void assign_sorted(const ConeHit* hits, size_t n) {
    size_ = static_cast<int>(n);
    for (size_t i = 0; i < n; ++i) hits_[i] = hits[i];
  }
  int size() const { return size_; }
  int capacity() const { return capacity_; }
  const ConeHit& operator[](int i) const { return hits_[i]; }

 private:
  int capacity_;
  int size_ = 0;
  std::array<ConeHit, kMaxHitList> hits_;
};

// Hits merged into others by build_hit_list, by rule.
struct MergeCounts {
  uint64_t coplanar = 0, surface = 0;
};

// Builds a cone's hit list from all its hits, independent of the order they arrived in:
// sorts them by depth, merges abutting pieces of one surface, ends the list where nothing
// behind can contribute (hidden_after), then keeps the closest K. Two merges, both only
// of hits whose masks are (nearly) disjoint, so that their coverages add exactly:
//  - coplanar polygons of one material (pieces of one flat surface: a tessellated disk
//    comes out solid however many triangles meet inside one cone); the merged hit sits at
//    their coverage-weighted point, which stays in the plane;
//  - with `merge_surfaces`, facets of one tessellated cylinder or cone that face the apex
//    the same way (one sheet of a convex surface, whose facets do not overlap as the apex
//    sees them). This is the paper's one hit per object: the cylinder is shaded once, at
//    its largest piece's representative point (a weighted point would lie inside the
//    cylinder, where its own facets shadow it), with the pieces' normals blended by
//    coverage.
void build_hit_list(const Scene& scene, std::vector<ConeHit>& all, CompositeMethod method, bool merge_surfaces,
                    HitList* out, MergeCounts* merges);

// Number of depth-sorted hits that can contribute: in mask mode, up to the hit where the
// union of opaque masks becomes full; in scalar mode, up to the first opaque hit covering
// the whole cone.
size_t hidden_after(const Scene& scene, const std::vector<ConeHit>& sorted, CompositeMethod method);

// hidden_after's rule, one opaque hit at a time in depth order: whether the list ends at
// this hit (`covered` carries the union of the masks so far). `full_cover`: the hit covers
// the whole cone (coverage >= kFullCoverage, full mask).
inline bool list_ends_at(CompositeMethod method, CoverageMask mask, bool full_cover, CoverageMask* covered) {
  if (method == CompositeMethod::scalar) return full_cover;
  *covered |= mask;
  return *covered == kFullMask;
}

// The order of hits: by depth, ties broken by primitive id so that it never depends on the
// order in which an accelerator delivered the candidates.
inline bool depth_order(double depth_a, uint32_t prim_a, double depth_b, uint32_t prim_b) {
  return depth_a < depth_b || (depth_a == depth_b && prim_a < prim_b);
}

// Whether a primitive could merge into hit `a` (see build_hit_list).
// Inline: the occlusion cutoff asks it of every visible hit for every candidate behind it.
inline bool mergeable(const Scene& scene, const ConeHit& a, uint32_t prim, bool merge_surfaces) {
  return may_merge(scene, a.prim, prim) || (merge_surfaces && same_surface(scene, a.prim, prim));
}

// Visible weight of each hit, front to back; returns their sum, the pixel's alpha, in [0, 1].
double composite_weights(const HitList& hits, CompositeMethod method, double* weights);

// What a shadow cone's occluders let through of the light, in [0, 1]: front to back, each
// hit blocks its coverage of what still reaches it, times its opacity (1 - its material's
// transmittance). With masks each sample direction keeps its own transmittance, so that
// occluders overlapping each other do not count twice; for opaque occluders the blocked
// fraction is composite_weights' alpha.
double composite_transmittance(const Scene& scene, const HitList& hits, CompositeMethod method);

}  // namespace ct
