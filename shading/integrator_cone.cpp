#include <algorithm>
#include <cmath>
#include <vector>

#include "core/surface_visibility.h"
#include "shading/cone_renderer.h"
#include "shading/list_end.h"
#include "shading/phong.h"
#include "shading/shadow_rays.h"

namespace ct {

// Every polygon a visible polygon hit could merge with (coplanar_same_material in
// core/plane_groups.h: same material, normals within 1e-9 in cosine, offsets within 1e-9
// of their size) lies within this distance of the hit's plane: 4.5e-5 rad of tilt over at
// most twice the largest bounding radius, plus the offset tolerance.
double ConeRenderer::merge_slack(const Scene& scene) {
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
double ConeRenderer::settled_depth(const std::vector<ConeHit>& all, double end, const ConeFrame& cone) const {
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

std::atomic<uint64_t> ConeRenderer::next_id_{1};

// Depth first: culling first stops at the depth that settled the cone of the pixel to the
// left, grown by kDepthFirstMargin (see render). Only the left neighbour, rendered just
// before by the same thread within a tile, keeps the counts independent of how threads
// share the tiles.
ConeRenderer::Settled& ConeRenderer::settled_left() {
  thread_local Settled left;
  return left;
}

namespace {
constexpr double kDepthFirstMargin = 1.1;
}  // namespace

double ConeRenderer::first_pass_depth(int x, int y) const {
  const Settled& left = settled_left();
  const bool predicted = o_.depth_first && o_.occlusion_cull && left.renderer == id_ && left.x == x - 1 &&
                         left.y == y && std::isfinite(left.depth);
  return predicted ? left.depth * kDepthFirstMargin : INFINITY;
}

// The settled depth of every column in the row this thread rendered last, for packets
// (their cones are culled before the left neighbour of each is settled).
ConeRenderer::SettledRow& ConeRenderer::settled_above() {
  thread_local SettledRow row;
  return row;
}

double ConeRenderer::first_pass_depth_from_above(int x, int y, double fallback) const {
  // Only a row above within the same tile, which this thread rendered just before.
  const int ts = std::max(1, o_.tile_size);
  const SettledRow& above = settled_above();
  if (!(o_.depth_first && o_.occlusion_cull) || y % ts == 0 || above.renderer != id_) return fallback;
  const size_t i = static_cast<size_t>(x);
  if (i >= above.row.size() || above.row[i] != y - 1 || !std::isfinite(above.depth[i])) return fallback;
  return above.depth[i] * kDepthFirstMargin;
}

// Pixels in runs of kConeBatch along the row (from multiples of it, as tiles start, and
// within the tile): the first pixel of a run culls the whole run's cones at once, each to
// its own first-pass depth, and every pixel of the run takes its list from there.
ConeRenderer::PacketCone ConeRenderer::packet_candidates(int x, int y) const {
  constexpr int kBatch = Accel::kConeBatch;
  struct Packet {
    uint64_t renderer = 0;
    int x0 = 0, y = -1, n = 0;
    double depth[kBatch];  // each cone's first-pass depth limit
    std::vector<uint32_t> lists[kBatch];
    // Each pixel's cone and frame (its z_far unclamped), which render takes from here
    // rather than making them again.
    Cone cones[kBatch];
    ConeFrame frames[kBatch];
    bool holds(uint64_t id, int px, int py) const { return renderer == id && y == py && px >= x0 && px < x0 + n; }
  };
  thread_local Packet packet;
  if (!packet.holds(id_, x, y)) {
    packet.renderer = 0;
    const int ts = std::max(1, o_.tile_size);
    const int tile_end = std::min((x / ts + 1) * ts, camera_.width());
    const int n = std::min(kBatch - x % kBatch, tile_end - x);
    // The first pass of each cone stops where the pixel above settled (in the tile's
    // first row, where the left neighbour of the run's first pixel did).
    const double left = first_pass_depth(x, y);
    ConeFrame limited[kBatch];
    for (int i = 0; i < n; ++i) {
      packet.depth[i] = first_pass_depth_from_above(x + i, y, left);
      packet.cones[i] = camera_.primary_cone(x + i, y);
      packet.frames[i] = ConeFrame::from(packet.cones[i]);
      limited[i] = packet.frames[i];
      limited[i].z_far = std::min(limited[i].z_far, packet.depth[i]);
    }
    if (!accel_.primary_candidates(limited, n, packet.lists)) return {nullptr, INFINITY, nullptr, nullptr};
    packet.renderer = id_;
    packet.x0 = x;
    packet.y = y;
    packet.n = n;
  }
  const int i = x - packet.x0;
  return {&packet.lists[i], packet.depth[i], &packet.cones[i], &packet.frames[i]};
}

PixelResult ConeRenderer::render_pixel(int x, int y, RenderCounters& counters, PixelTrace* trace) const {
  auto cull = [&](const ConeFrame& frame, auto&& visit, ConeCounters& cc) {
    accel_.cone_candidates(frame, ConeKind::primary, CandidateSink(visit), cc);
  };
  const PacketCone packet = o_.packets && accel_.batches_primary_cones()
                                ? packet_candidates(x, y)
                                : PacketCone{nullptr, INFINITY, nullptr, nullptr};
  if (const std::vector<uint32_t>* list = packet.candidates) {
    // The first pass takes the packet's list; a second pass culls this cone alone.
    return render(
        x, y, *packet.cone, *packet.frame,
        [&](const ConeFrame& frame, auto&& visit, ConeCounters& cc, bool first_pass) {
          if (!first_pass) return cull(frame, visit, cc);
          cc.candidates += list->size();
          for (uint32_t p : *list) visit(p);
        },
        true, packet.first_depth, counters, trace);
  }
  const Cone cone = camera_.primary_cone(x, y);
  return render(
      x, y, cone, ConeFrame::from(cone),
      [&](const ConeFrame& frame, auto&& visit, ConeCounters& cc, bool) { cull(frame, visit, cc); }, true,
      first_pass_depth(x, y), counters, trace);
}

PixelResult ConeRenderer::render_pixel_from(int x, int y, std::span<const uint32_t> candidates,
                                            RenderCounters& counters, PixelTrace* trace) const {
  const Cone cone = camera_.primary_cone(x, y);
  return render(
      x, y, cone, ConeFrame::from(cone),
      [&](const ConeFrame&, auto&& visit, ConeCounters& cc, bool) {
        cc.candidates += candidates.size();
        for (uint32_t p : candidates) visit(p);
      },
      false, INFINITY, counters, trace);  // an inherited list knows no depth
}

PixelResult ConeRenderer::background() const {
  PixelResult px;
  px.rgb = scene_.background;
  return px;
}

template <class Gather>
PixelResult ConeRenderer::render(int x, int y, const Cone& cone, const ConeFrame& frame, Gather&& gather,
                                 bool depth_limited, double first_depth, RenderCounters& counters,
                                 PixelTrace* trace) const {
  ConeCounters cc;
  cc.cones = 1;
  // Candidates front to back by a lower bound of their depth, so that once the hits found
  // so far hide everything behind some depth (hidden_after), or K of them that merge with
  // nothing lie in front of it (ListEnd), the candidates beyond it get no coverage
  // evaluation: they would end up behind the list's end anyway. What is kept
  // does not depend on the order the candidates arrived in, so brute force, every culling
  // strategy and the Warnock lists give the same hit lists.
  thread_local std::vector<std::pair<double, uint32_t>> candidates;
  thread_local std::vector<ConeHit> all;
  // The opaque hits so far in depth order (as build_hit_list orders them: depth, then id),
  // with what hidden_after reads of them. Kept sorted as hits arrive, so that finding the
  // cutoff costs one pass over them, not a sort of every hit per hit: a cone over a
  // sub-pixel sphereflake has dozens of hits, and re-sorting them all was quadratic.
  struct OpaqueHit {
    double depth;
    uint32_t prim;
    CoverageMask mask;
    bool full_cover;  // covers the whole cone (what scalar compositing hides behind)
  };
  thread_local std::vector<OpaqueHit> opaque;
  // What lies behind the list's K-th entry is skipped (shading/list_end.h).
  thread_local ListEnd list_end;
  candidates.clear();
  all.clear();
  opaque.clear();
  list_end.reset(o_.hitlist, o_.surface_merge);
  uint64_t behind_list = 0;
  // When to run the quick in/out test. With a few candidates (Embree culling on most
  // scenes) all of them are sorted and tested lazily, front to back, so that hidden ones
  // are never tested; with many (brute force, rings' 181 per cone, big Warnock lists)
  // they are tested as they arrive and only the survivors are sorted. Measured on SPD:
  // lazy is 3-5% faster on the mesh scenes (7 candidates per cone), eager 3-9% faster on
  // rings, and eager spares brute force sorting every primitive for every cone.
  constexpr size_t kEagerInout = 32;
  thread_local std::vector<uint32_t> arrived, seen;
  double cutoff = INFINITY;
  CoverageMask opaque_union = 0;
  // Only the facets of tessellated cylinders have a front of their own to hide behind.
  const bool back_facets_hide = o_.surface_merge && !scene_.surfaces.empty();
  // Tests one batch of arrived candidates; cutoff and opaque_union carry over to the next.
  auto test_arrived = [&] {
    candidates.clear();
    const bool lazy = arrived.size() <= kEagerInout;
    for (uint32_t prim : arrived) {
      // A back facet that its own cylinder's front hides contributes nothing, wherever it
      // lies: skipped before anything else (cheaper than the in/out test).
      if (back_facets_hide && hidden_by_own_front(scene_, frame, prim)) {
        ++counters.hidden_back_facets;
        continue;
      }
      if (!lazy) {
        ++cc.inout_tests;
        if (!cone_may_touch(scene_, frame, prim)) continue;
      }
      candidates.emplace_back(near_depth(scene_, prim, frame.apex), prim);
    }
    std::sort(candidates.begin(), candidates.end());
    for (const auto& [near, prim] : candidates) {
      if (o_.occlusion_cull && list_end.skips(scene_, all, prim, near)) {
        ++behind_list;
        continue;
      }
      if (o_.occlusion_cull && near > cutoff) {
        // Hidden, unless it is a piece of a visible surface that it would merge into.
        // Only polygons merge; and once no visible hit is a polygon, neither this candidate
        // nor any after it (all nearer bounds beyond the cutoff, which only decreases) can be
        // kept, so the loop ends.
        bool visible_polygon = false, merges_into_visible = false;
        for (const ConeHit& h : all) {
          if (h.depth > cutoff || scene_.kind(h.prim) != PrimKind::polygon) continue;
          visible_polygon = true;
          if (mergeable(scene_, h, prim, o_.surface_merge)) {
            merges_into_visible = true;
            break;
          }
        }
        if (!visible_polygon) break;
        if (!merges_into_visible) continue;
      }
      if (lazy) {
        ++cc.inout_tests;
        if (!cone_may_touch(scene_, frame, prim)) continue;
      }
      ConeHit h;
      if (!cone_coverage(scene_, frame, prim, o_.coverage, &h, cc)) continue;
      all.push_back(h);
      list_end.add(scene_, h);
      if (!scene_.opaque(prim)) continue;
      opaque_union |= h.mask;
      const OpaqueHit entry{h.depth, h.prim, h.mask, h.coverage >= kFullCoverage && h.mask == kFullMask};
      opaque.insert(std::upper_bound(opaque.begin(), opaque.end(), entry,
                                     [](const OpaqueHit& a, const OpaqueHit& b) {
                                       return depth_order(a.depth, a.prim, b.depth, b.prim);
                                     }),
                    entry);
      // The cutoff is where hidden_after would end the list of every hit so far. Only a hit
      // that completes the masks' union (or covers the cone, scalar) can end it, and a hit
      // behind the cutoff leaves it where it is.
      const bool may_hide = o_.composite == CompositeMethod::mask ? opaque_union == kFullMask : entry.full_cover;
      if (!may_hide || !(h.depth < cutoff)) continue;
      CoverageMask covered = 0;
      for (const OpaqueHit& o : opaque) {
        if (list_ends_at(o_.composite, o.mask, o.full_cover, &covered)) {
          cutoff = std::min(cutoff, o.depth);
          break;
        }
      }
    }
  };
  auto collect = [&](uint32_t prim) { arrived.push_back(prim); };
  // Depth first: culling first stops at first_depth (first_pass_depth). The hit list is
  // final if what was found settles this cone before that depth (settled_depth); otherwise
  // culling runs again over the whole depth range and the new candidates are tested too.
  // Either way the list is the one a single pass would build (settled_depth says why).
  const bool depth_first = depth_limited && o_.depth_first && o_.occlusion_cull;
  ConeFrame first = frame;
  if (depth_first) first.z_far = std::min(frame.z_far, first_depth);
  arrived.clear();
  gather(first, collect, cc, true);
  test_arrived();
  // The nearer of the two ends (each settles the list alone; settled_depth grows with its
  // end, so this is the smaller of the two settled depths); the K-th standalone hit's
  // depth grown a hair, since a hit at exactly its depth may sort before it.
  auto settled_now = [&] { return settled_depth(all, std::min(cutoff, list_end.depth() * (1 + 1e-9)), frame); };
  double settled = settled_now();
  if (first.z_far < frame.z_far && !(settled <= first.z_far)) {
    seen.assign(arrived.begin(), arrived.end());
    std::sort(seen.begin(), seen.end());
    arrived.clear();
    ConeCounters again;  // the repeats are not handed to the in/out test again
    gather(frame, collect, again, false);
    std::erase_if(arrived, [&](uint32_t p) { return std::binary_search(seen.begin(), seen.end(), p); });
    cc.candidates += arrived.size();
    ++counters.depth_first_repeats;
    test_arrived();
    settled = settled_now();
  }
  if (depth_first) {
    settled_left() = {id_, x, y, settled};
    SettledRow& above = settled_above();
    if (above.renderer != id_) above = {id_, {}, {}};
    if (static_cast<size_t>(x) >= above.row.size()) {
      above.row.resize(x + 1, -1);
      above.depth.resize(x + 1, INFINITY);
    }
    above.row[x] = y;
    above.depth[x] = settled;
  }
  counters.of(ConeKind::primary) += cc;
  if (all.empty()) {
    // Nothing touched the cone (most of a frame, often): the background, without building
    // and compositing an empty list. Nothing was skipped either: that takes K hits.
    PixelResult px = background();
    px.primary = cc;
    if (trace) trace->cone = cone;
    return px;
  }
  const uint64_t hit_count = all.size();
  thread_local HitList hits(kMaxHitList);
  hits.reset(o_.hitlist);
  MergeCounts merges;
  build_hit_list(scene_, all, o_.composite, o_.surface_merge, &hits, &merges);
  counters.merged_hits += merges.coplanar;
  counters.surface_merged_hits += merges.surface;
  counters.behind_list_end += behind_list;
  if (all.size() > static_cast<size_t>(hits.capacity()) || behind_list > 0) ++counters.hitlist_overflows;

  double weights[kMaxHitList];
  PixelResult px;
  px.alpha = composite_weights(hits, o_.composite, weights);
  px.primary = cc;
  if (hits.size() > 0) px.depth = hits[0].depth;
  for (int i = 0; i < hits.size(); ++i) {
    const Vec3 c = weights[i] > 0 ? shade(hits[i], cone, counters) : Vec3{};
    px.rgb += c * weights[i];
    if (trace) {
      trace->hits.push_back(hits[i]);
      trace->weights.push_back(weights[i]);
      trace->colors.push_back(c);
    }
  }
  px.rgb += scene_.background * (1.0 - px.alpha);
  if (trace) {
    trace->cone = cone;
    trace->hits_total = hit_count;
  }
  return px;
}

Vec3 ConeRenderer::shade(const ConeHit& h, const Cone& cone, RenderCounters& counters) const {
  const Material& m = scene_.materials[scene_.material_of(h.prim)];
  const Vec3 view = normalize(cone.apex() - h.point);
  double shine = m.shine;
  if (o_.phong_clamp && scene_.kind(h.prim) == PrimKind::sphere) {
    // The normal turns by footprint / R radians across the footprint on a sphere;
    // flat polygons and planes have a single normal.
    const Sphere& s = scene_.spheres[scene_.local_index(h.prim)];
    const double cos_i = std::fabs(dot(h.normal, view));
    const double footprint = h.footprint / std::max(cos_i, 0.05);
    shine = clamp_phong_exponent(m.shine, footprint / s.radius);
  }
  const ShadowRays shadows(accel_, h.prim, o_.shadows, counters);
  return shade_phong(scene_, m, h.point, h.normal, view, shine, shadows);
}


std::unique_ptr<PixelRenderer> make_cone_renderer(const Scene& scene, const Accel& accel,
                                                  const Camera& camera, const RenderOptions& o) {
  return std::make_unique<ConeRenderer>(scene, accel, camera, o);
}

}  // namespace ct
