#include <algorithm>
#include <cmath>
#include <vector>

#include "shading/cone_renderer.h"
#include "shading/phong.h"
#include "shading/shadow_rays.h"

namespace ct {

PixelResult ConeRenderer::render_pixel(int x, int y, RenderCounters& counters, PixelTrace* trace) const {
  return render(
      x, y,
      [&](const ConeFrame& frame, auto&& visit, ConeCounters& cc) {
        accel_.cone_candidates(frame, ConeKind::primary, CandidateSink(visit), cc);
      },
      counters, trace);
}

PixelResult ConeRenderer::render_pixel_from(int x, int y, std::span<const uint32_t> candidates,
                                            RenderCounters& counters, PixelTrace* trace) const {
  return render(
      x, y,
      [&](const ConeFrame&, auto&& visit, ConeCounters& cc) {
        cc.candidates += candidates.size();
        for (uint32_t p : candidates) visit(p);
      },
      counters, trace);
}

PixelResult ConeRenderer::background() const {
  PixelResult px;
  px.rgb = scene_.background;
  return px;
}

template <class Gather>
PixelResult ConeRenderer::render(int x, int y, Gather&& gather, RenderCounters& counters, PixelTrace* trace) const {
  const Cone cone = camera_.primary_cone(x, y);
  const ConeFrame frame = ConeFrame::from(cone);
  ConeCounters cc;
  cc.cones = 1;
  // Candidates front to back by a lower bound of their depth, so that once the hits found
  // so far hide everything behind some depth (hidden_after), the candidates beyond it get
  // no coverage evaluation: they would end up behind the list's end anyway. What is kept
  // does not depend on the order the candidates arrived in, so brute force, every culling
  // strategy and the Warnock lists give the same hit lists.
  thread_local std::vector<std::pair<double, uint32_t>> candidates;
  thread_local std::vector<ConeHit> all, sorted;
  candidates.clear();
  all.clear();
  // When to run the quick in/out test. With a few candidates (Embree culling on most
  // scenes) all of them are sorted and tested lazily, front to back, so that hidden ones
  // are never tested; with many (brute force, rings' 181 per cone, big Warnock lists)
  // they are tested as they arrive and only the survivors are sorted. Measured on SPD:
  // lazy is 3-5% faster on the mesh scenes (7 candidates per cone), eager 3-9% faster on
  // rings, and eager spares brute force sorting every primitive for every cone.
  constexpr size_t kEagerInout = 32;
  thread_local std::vector<uint32_t> arrived;
  arrived.clear();
  auto collect = [&](uint32_t prim) { arrived.push_back(prim); };
  gather(frame, collect, cc);
  const bool lazy = arrived.size() <= kEagerInout;
  for (uint32_t prim : arrived) {
    if (!lazy) {
      ++cc.inout_tests;
      if (!cone_may_touch(scene_, frame, prim)) continue;
    }
    candidates.emplace_back(near_depth(scene_, prim, frame.apex), prim);
  }
  std::sort(candidates.begin(), candidates.end());
  double cutoff = INFINITY;
  CoverageMask opaque_union = 0;
  for (const auto& [near, prim] : candidates) {
    if (o_.occlusion_cull && near > cutoff) {
      // Hidden, unless it is a piece of a visible flat surface that it would merge into.
      // Only polygons merge; and once no visible hit is a polygon, neither this candidate
      // nor any after it (all nearer bounds beyond the cutoff, which only decreases) can be
      // kept, so the loop ends.
      bool visible_polygon = false, merges_into_visible = false;
      for (const ConeHit& h : all) {
        if (h.depth > cutoff || scene_.kind(h.prim) != PrimKind::polygon) continue;
        visible_polygon = true;
        if (mergeable(scene_, h, prim)) {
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
    if (scene_.materials[scene_.material_of(prim)].transmittance > 0) continue;
    opaque_union |= h.mask;
    const bool may_hide = o_.composite == CompositeMethod::mask ? opaque_union == kFullMask
                                                                : h.coverage >= kFullCoverage && h.mask == kFullMask;
    if (may_hide) {
      sorted.assign(all.begin(), all.end());
      std::sort(sorted.begin(), sorted.end(),
                [](const ConeHit& a, const ConeHit& b) { return a.depth < b.depth || (a.depth == b.depth && a.prim < b.prim); });
      // The union is full here, so at least one hit is visible and the list ends at one.
      const size_t visible = hidden_after(scene_, sorted, o_.composite);
      cutoff = std::min(cutoff, sorted[visible - 1].depth);
    }
  }
  counters.of(ConeKind::primary) += cc;
  const uint64_t hit_count = all.size();
  thread_local HitList hits(kMaxHitList);
  hits.reset(o_.hitlist);
  uint64_t merges = 0;
  build_hit_list(scene_, all, o_.composite, &hits, &merges);
  counters.merged_hits += merges;
  if (all.size() > static_cast<size_t>(hits.capacity())) ++counters.hitlist_overflows;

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
                                                  const CameraModel& camera, const RenderOptions& o) {
  return std::make_unique<ConeRenderer>(scene, accel, camera, o);
}

}  // namespace ct
