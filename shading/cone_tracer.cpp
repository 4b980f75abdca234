#include "shading/cone_tracer.h"

#include <algorithm>

#include "core/geometry/surface_visibility.h"

namespace ct {

void Cutoff::add_opaque(const ConeHit& h) {
  union_ |= h.mask;
  const OpaqueHit entry{h.depth, h.prim, h.mask, h.coverage >= kFullCoverage && h.mask == kFullMask};
  opaque_.insert(std::upper_bound(opaque_.begin(), opaque_.end(), entry,
                                  [](const OpaqueHit& a,
                                     const OpaqueHit& b) { return depth_order(a.depth, a.prim, b.depth, b.prim); }),
                 entry);
  // Only a hit that completes the masks' union (or covers the cone, scalar) can end the
  // list, and a hit behind the cutoff leaves it where it is.
  const bool may_hide = method_ == CompositeMethod::mask ? union_ == kFullMask : entry.full_cover;
  if (!may_hide || !(h.depth < depth_)) return;
  CoverageMask covered = 0;
  for (const OpaqueHit& o : opaque_) {
    if (list_ends_at(method_, o.mask, o.full_cover, &covered)) {
      depth_ = std::min(depth_, o.depth);
      return;
    }
  }
}

ConeTracer::ConeTracer(const Scene& scene, const Accel& accel, const RenderOptions& o)
    : scene_(scene), accel_(accel), o_(o), merge_slack_(merge_slack(scene)),
      back_facets_hide_(o.surface_merge && !scene.surfaces.empty()) {}

// Every polygon a visible polygon hit could merge with (coplanar_same_material in
// core/plane_groups.h: same material, normals within 1e-9 in cosine, offsets within 1e-9
// of their size) lies within this distance of the hit's plane: 4.5e-5 rad of tilt over at
// most twice the largest bounding radius, plus the offset tolerance.
double ConeTracer::merge_slack(const Scene& scene) {
  double r = 0;
  for (const Polygon& p : scene.polygons) r = std::max(r, p.bound_radius);
  return 1e-4 * r;
}

// The axial depth behind which nothing can change this cone's hit list, given the hits
// found so far: a primitive that culling did not return for depths up to D has no point in
// the cone nearer than D (axially, so its hits are farther than D). So with D >= `end`
// (where everything behind is hidden: the cutoff; or where the K-th standalone hit lies:
// ListEnd::depth) it ends up behind the list's end, and with D beyond the far end of the
// plane of each polygon hit in front of `end` (grown by merge_slack_) and of its surface's
// bounding sphere (when facets of one cylinder merge) it cannot merge into one. Infinite
// while nothing ends the list, or when such a polygon's plane is as steep as the cone's rim.
double ConeTracer::settled_depth(const std::vector<ConeHit>& all, double end, const ConeFrame& cone) const {
  if (!std::isfinite(end)) return INFINITY;
  double settled = end;
  for (const ConeHit& h : all) {
    if (h.depth > end || scene_.kind(h.prim) != PrimKind::polygon) continue;
    const Polygon& p = scene_.polygons[scene_.local_index(h.prim)];
    const ConePlaneSpan span = cone_plane_span(cone, p.normal, scene_.vertices[p.first]);
    if (!span.bounded) return INFINITY;
    settled = std::max(settled, (span.distance + merge_slack_) / span.steep * (1 + 1e-9));
    if (o_.surface_merge && p.surface != kNoSurface) {
      const TessellatedSurface& sf = scene_.surfaces[p.surface];
      settled = std::max(settled, (dot(sf.bound_center - cone.apex, cone.frame.w) + sf.bound_radius) * (1 + 1e-9));
    }
  }
  return settled;
}

void ConeTracer::gather(const ConeFrame& pass, ConeKind kind, const CandidateSource& source, bool first_pass,
                        std::vector<uint32_t>& arrived, ConeCounters& cc) const {
  if (source.kind == CandidateSource::inherited || (source.kind == CandidateSource::packet && first_pass)) {
    cc.candidates += source.list.size();
    arrived.insert(arrived.end(), source.list.begin(), source.list.end());
    return;
  }
  auto collect = [&](uint32_t prim) { arrived.push_back(prim); };
  accel_.cone_candidates(pass, kind, CandidateSink(collect), cc);
  if (source.skip != CandidateSource::kNone || source.skip_too != CandidateSource::kNone)
    cc.candidates -= std::erase_if(arrived, [&](uint32_t p) { return p == source.skip || p == source.skip_too; });
}

// A candidate beyond the cutoff is hidden, unless it is a piece of a visible polygon hit
// that it would merge into (only polygons merge).
bool ConeTracer::merges_into_visible(ConeScratch& s, uint32_t prim) const {
  if (!s.merges.shares_key(scene_, s.all, prim)) return false;
  for (const ConeHit& h : s.all)
    if (!(h.depth > s.cutoff.depth()) && scene_.kind(h.prim) == PrimKind::polygon &&
        mergeable(scene_, h, prim, o_.surface_merge))
      return true;
  return false;
}

void ConeTracer::test_front_to_back(const ConeFrame& frame, ConeScratch& s, ConeCounters& cc,
                                    RenderCounters& counters) const {
  // When to run the quick in/out test. With a few candidates (Embree culling on most
  // scenes) all of them are sorted and tested lazily, front to back, so that hidden ones
  // are never tested; with many (brute force, rings' 181 per cone, big Warnock lists)
  // they are tested as they arrive and only the survivors are sorted. Measured on SPD:
  // lazy is 3-5% faster on the mesh scenes (7 candidates per cone), eager 3-9% faster on
  // rings, and eager spares brute force sorting every primitive for every cone.
  constexpr size_t kEagerInout = 32;
  s.sorted.clear();
  const bool lazy = s.arrived.size() <= kEagerInout;
  for (uint32_t prim : s.arrived) {
    // A back facet that its own cylinder's front hides contributes nothing, wherever it
    // lies: skipped before anything else (cheaper than the in/out test).
    if (back_facets_hide_ && hidden_by_own_front(scene_, frame, prim)) {
      ++counters.hidden_back_facets;
      continue;
    }
    if (!lazy) {
      ++cc.inout_tests;
      if (!cone_may_touch(scene_, frame, prim)) continue;
    }
    s.sorted.emplace_back(near_depth(scene_, prim, frame.apex), prim);
  }
  std::sort(s.sorted.begin(), s.sorted.end());
  // Once the hits so far hide everything behind some depth (the cutoff), or K of them that
  // merge with nothing lie in front of it (ListEnd), the candidates beyond it get no
  // coverage evaluation: they would end up behind the list's end anyway.
  for (const auto& [near, prim] : s.sorted) {
    if (o_.occlusion_cull && s.list_end.skips(scene_, s.all, s.merges, prim, near)) {
      ++s.behind_list;
      continue;
    }
    if (o_.occlusion_cull && near > s.cutoff.depth()) {
      // Once no visible hit is a polygon, neither this candidate nor any after it (all
      // nearer bounds beyond the cutoff, which only moves nearer) can be kept.
      const bool visible_polygon = std::any_of(s.all.begin(), s.all.end(), [&](const ConeHit& h) {
        return !(h.depth > s.cutoff.depth()) && scene_.kind(h.prim) == PrimKind::polygon;
      });
      if (!visible_polygon) break;
      if (!merges_into_visible(s, prim)) continue;
    }
    if (lazy) {
      ++cc.inout_tests;
      if (!cone_may_touch(scene_, frame, prim)) continue;
    }
    ConeHit h;
    if (!cone_coverage(scene_, frame, prim, o_.coverage, &h, cc)) continue;
    s.all.push_back(h);
    s.list_end.add(scene_, h);
    s.merges.add(scene_, h);
    if (!scene_.opaque(prim)) continue;
    s.cutoff.add_opaque(h);
  }
}

void ConeTracer::build_list(ConeScratch& s, int k, RenderCounters& counters) const {
  s.hits.reset(k);
  // Nothing touched the cone (most of a frame, often): nothing to build. Nothing was
  // skipped either: that takes K hits.
  if (s.all.empty()) return;
  MergeCounts merges;
  build_hit_list(scene_, s.all, o_.composite, o_.surface_merge, &s.hits, &merges);
  counters.merged_hits += merges.coplanar;
  counters.surface_merged_hits += merges.surface;
  counters.behind_list_end += s.behind_list;
  if (s.all.size() > static_cast<size_t>(s.hits.capacity()) || s.behind_list > 0) ++counters.hitlist_overflows;
}

TracedCone ConeTracer::trace(const ConeFrame& frame, ConeKind kind, const CandidateSource& source, double first_depth,
                             ConeScratch& s, RenderCounters& counters) const {
  ConeCounters cc;
  cc.cones = 1;
  s.all.clear();
  s.cutoff.reset(o_.composite);
  const int k = list_size(kind);
  s.list_end.reset(k, o_.surface_merge);
  s.merges.reset(o_.surface_merge);
  s.behind_list = 0;
  const bool depth_first = source.kind != CandidateSource::inherited && o_.depth_first && o_.occlusion_cull;
  // The first pass's frame: the cone itself, or a copy stopping at first_depth.
  ConeFrame limited;
  const bool limits = depth_first && first_depth < frame.z_far;
  if (limits) {
    limited = frame;
    limited.z_far = first_depth;
  }
  const ConeFrame& first = limits ? limited : frame;
  s.arrived.clear();
  gather(first, kind, source, true, s.arrived, cc);
  test_front_to_back(frame, s, cc, counters);
  // The nearer of the two ends (each settles the list alone; settled_depth grows with its
  // end, so this is the smaller of the two settled depths); the K-th standalone hit's
  // depth grown a hair, since a hit at exactly its depth may sort before it.
  auto settled_now = [&] {
    return settled_depth(s.all, std::min(s.cutoff.depth(), s.list_end.depth() * (1 + 1e-9)), frame);
  };
  double settled = settled_now();
  if (first.z_far < frame.z_far && !(settled <= first.z_far)) {
    s.seen.assign(s.arrived.begin(), s.arrived.end());
    std::sort(s.seen.begin(), s.seen.end());
    s.arrived.clear();
    ConeCounters again;  // the repeats are not handed to the in/out test again
    gather(frame, kind, source, false, s.arrived, again);
    std::erase_if(s.arrived, [&](uint32_t p) { return std::binary_search(s.seen.begin(), s.seen.end(), p); });
    cc.candidates += s.arrived.size();
    ++counters.depth_first_repeats;
    test_front_to_back(frame, s, cc, counters);
    settled = settled_now();
  }
  counters.of(kind) += cc;
  const uint64_t found = s.all.size();
  build_list(s, k, counters);
  return {cc, settled, found};
}

}  // namespace ct
