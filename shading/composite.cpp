#include "shading/composite.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "core/plane_groups.h"

namespace ct {

namespace {

bool closer(const ConeHit& a, const ConeHit& b) { return depth_order(a.depth, a.prim, b.depth, b.prim); }

}  // namespace

void HitList::insert(const ConeHit& hit) {
  if (size_ == capacity_) {
    if (!closer(hit, hits_[size_ - 1])) return;
    --size_;  // drop the farthest
  }
  int i = size_++;
  while (i > 0 && closer(hit, hits_[i - 1])) {
    hits_[i] = hits_[i - 1];
    --i;
  }
  hits_[i] = hit;
}

size_t hidden_after(const Scene& scene, const std::vector<ConeHit>& sorted, CompositeMethod method) {
  // Mask compositing gives a hit behind a full union of opaque masks exactly zero weight;
  // scalar compositing gives a hit behind one opaque full cover at most 1e-9. The list
  // ends there, so every path (brute force, each culling strategy, the Warnock driver's
  // pruned lists) keeps the same list whatever it did not evaluate behind that point.
  CoverageMask covered = 0;
  for (size_t i = 0; i < sorted.size(); ++i) {
    const ConeHit& h = sorted[i];
    if (!scene.opaque(h.prim)) continue;
    if (list_ends_at(method, h.mask, h.coverage >= kFullCoverage && h.mask == kFullMask, &covered)) return i + 1;
  }
  return sorted.size();
}

namespace {

// Two pieces of one surface abut when their masks share at most this many samples: a
// sample on a shared edge may land in both.
constexpr int kSharedEdgeSamples = 2;

bool abut(const ConeHit& a, const ConeHit& b) { return std::popcount(a.mask & b.mask) <= kSharedEdgeSamples; }

void add_coverage(ConeHit& into, const ConeHit& piece) {
  into.coverage = std::min(into.coverage + piece.coverage, 1.0);
  into.mask |= piece.mask;
}

// A kept hit that pieces of its polygons' plane group may merge into.
struct GroupHit {
  uint32_t group;
  size_t index;
};

// A kept hit that pieces of its tessellated surface may merge into.
struct SurfaceHit {
  uint32_t surface;
  bool faces_apex;
  size_t index;
  double largest;  // coverage of the piece whose point the kept hit carries
  Vec3 blended;    // the pieces' normals weighted by their coverage
};

// Merges h into the kept hit of its plane group that is coplanar with it, of its material
// and abutting it (the pieces' points, normals and depths averaged by coverage); false
// when there is none.
bool merge_coplanar(const Scene& scene, std::vector<ConeHit>& all, const std::vector<GroupHit>& grouped,
                    uint32_t group, const ConeHit& h) {
  for (const auto& [kept_group, j] : grouped) {
    ConeHit& k = all[j];
    if (kept_group != group || !coplanar_same_material(scene, k.prim, h.prim) || !abut(k, h)) continue;
    const double w = k.coverage + h.coverage;
    k.point = (k.point * k.coverage + h.point * h.coverage) / w;
    k.normal = normalize(k.normal * k.coverage + h.normal * h.coverage);
    k.depth = (k.depth * k.coverage + h.depth * h.coverage) / w;
    k.footprint = std::max(k.footprint, h.footprint);
    add_coverage(k, h);
    return true;
  }
  return false;
}

// Merges h into the kept hit of its surface that faces the same way and abuts it; false
// when there is none.
bool merge_into_surface(std::vector<ConeHit>& all, std::vector<SurfaceHit>& sheets, uint32_t surface,
                        const ConeHit& h) {
  for (SurfaceHit& sh : sheets) {
    ConeHit& k = all[sh.index];
    if (sh.surface != surface || sh.faces_apex != h.faces_apex || !abut(k, h)) continue;
    // The pieces' normals blended by coverage, as the facets' diffuse shading would
    // blend (measured on rings against 256 rays per pixel: 0.011 mean error, against
    // 0.015 with the largest piece's normal and 0.016 shading every facet, at K = 8).
    sh.blended = sh.blended + h.normal * h.coverage;
    if (h.coverage > sh.largest) {
      sh.largest = h.coverage;
      const double coverage = k.coverage;
      const CoverageMask mask = k.mask;
      k = h;  // point, depth, footprint and the primitive shadow rays skip
      k.coverage = coverage;
      k.mask = mask;
    }
    k.normal = normalize(sh.blended);
    add_coverage(k, h);
    return true;
  }
  return false;
}

// Merges the hits of `all` (in depth order) into the nearest kept hit of each surface and
// keeps the rest in place; returns whether any merged. Only hits of polygons with a plane
// group or a surface can merge (no curved primitive, and most polygons have neither), so
// only the kept hits listed here are compared.
bool merge_surface_pieces(const Scene& scene, std::vector<ConeHit>& all, bool merge_surfaces, MergeCounts* merges) {
  thread_local std::vector<GroupHit> grouped;
  thread_local std::vector<SurfaceHit> sheets;
  grouped.clear();
  sheets.clear();
  size_t kept = 0;
  bool any_merge = false;
  for (size_t i = 0; i < all.size(); ++i) {
    const ConeHit h = all[i];
    const uint32_t group = plane_group_of(scene, h.prim);
    const uint32_t surface = merge_surfaces ? surface_of(scene, h.prim) : kNoSurface;
    bool merged = false;
    if (group != kNoPlaneGroup && merge_coplanar(scene, all, grouped, group, h)) {
      merged = true;
      if (merges) ++merges->coplanar;
    } else if (surface != kNoSurface && merge_into_surface(all, sheets, surface, h)) {
      merged = true;
      if (merges) ++merges->surface;
    }
    any_merge |= merged;
    if (!merged) {
      if (group != kNoPlaneGroup) grouped.push_back({group, kept});
      if (surface != kNoSurface) sheets.push_back({surface, h.faces_apex, kept, h.coverage, h.normal * h.coverage});
      all[kept++] = h;
    }
  }
  all.resize(kept);
  return any_merge;
}

}  // namespace

void build_hit_list(const Scene& scene, std::vector<ConeHit>& all, CompositeMethod method, bool merge_surfaces,
                    HitList* out, MergeCounts* merges) {
  std::sort(all.begin(), all.end(), closer);
  out->clear();
  // A merged hit's depth moves within its surface: restore the order before truncating.
  if (merge_surface_pieces(scene, all, merge_surfaces, merges)) std::sort(all.begin(), all.end(), closer);
  all.resize(hidden_after(scene, all, method));
  out->assign_sorted(all.data(), std::min<size_t>(all.size(), out->capacity()));
}

double composite_weights(const HitList& hits, CompositeMethod method, double* weights) {
  double alpha = 0;
  CoverageMask covered = 0;
  for (int i = 0; i < hits.size(); ++i) {
    const ConeHit& h = hits[i];
    double v;
    if (method == CompositeMethod::scalar) {
      v = h.coverage * (1.0 - alpha);
    } else {
      const int own = std::popcount(h.mask);
      if (own > 0) {
        v = h.coverage * std::popcount(h.mask & ~covered) / own;
      } else {
        // Smaller than the sample spacing: assume it is as hidden as the cone on average.
        v = h.coverage * (1.0 - std::popcount(covered) / double(kMaskSamples));
      }
      covered |= h.mask;
    }
    v = std::clamp(v, 0.0, 1.0 - alpha);
    weights[i] = v;
    alpha += v;
  }
  return std::min(alpha, 1.0);
}

double composite_transmittance(const Scene& scene, const HitList& hits, CompositeMethod method) {
  if (method == CompositeMethod::scalar) {
    double through = 1;
    for (int i = 0; i < hits.size(); ++i) {
      const ConeHit& h = hits[i];
      through *= 1.0 - h.coverage * (1.0 - scene.materials[scene.material_of(h.prim)].transmittance);
    }
    return std::clamp(through, 0.0, 1.0);
  }
  double reaching[kMaskSamples];  // what reaches each sample direction through the hits so far
  std::fill_n(reaching, kMaskSamples, 1.0);
  double blocked = 0;
  for (int i = 0; i < hits.size(); ++i) {
    const ConeHit& h = hits[i];
    const double t = scene.materials[scene.material_of(h.prim)].transmittance;
    const int own = std::popcount(h.mask);
    double reach = 0;
    if (own > 0) {
      for (CoverageMask m = h.mask; m; m &= m - 1) reach += reaching[std::countr_zero(m)];
      reach /= own;
      for (CoverageMask m = h.mask; m; m &= m - 1) reaching[std::countr_zero(m)] *= t;
    } else {
      // Smaller than the sample spacing: as reached as the cone on average.
      for (double r : reaching) reach += r;
      reach /= kMaskSamples;
    }
    blocked += h.coverage * (1.0 - t) * reach;
  }
  return std::clamp(1.0 - blocked, 0.0, 1.0);
}

}  // namespace ct
