#include <algorithm>
#include <cmath>

#include "core/geometry/cone_optics.h"
#include "shading/ambient.h"
#include "shading/cone_renderer.h"
#include "shading/phong.h"
#include "shading/reflection_path.h"
#include "shading/shadow_rays.h"
#include "shading/texture.h"

namespace ct {

namespace {
// Depth first: culling first stops at the depth that settled a neighbour's cone, grown by
// this margin.
constexpr double kDepthFirstMargin = 1.1;
}  // namespace

ConeRenderer::ConeRenderer(const RenderSetup& setup)
    : scene_(setup.scene), accel_(setup.accel), camera_(setup.camera), o_(setup.options),
      tracer_(setup.scene, setup.accel, setup.options), shadows_(setup.scene, tracer_, setup.options),
      ambient_(setup.scene, tracer_, setup.options), ambient_enabled_(ambient_enabled(setup.scene, setup.options)),
      packets_(o_.packets && accel_.batches_primary_cones()), depth_first_(o_.depth_first && o_.occlusion_cull),
      max_apex_(1e4 * shadows_.extent) {}

// Only neighbours this thread rendered just before within the run (or the pixel left of
// the run, when the tile loop says it was the last one), so that the counts do not depend
// on how threads share the tiles.
double ConeRenderer::depth_from_left(const PixelRun& run, int x, const RenderScratch& s) const {
  const bool known = depth_first_ && (x > run.x0 || run.after_left) && std::isfinite(s.settled.left);
  return known ? s.settled.left * kDepthFirstMargin : INFINITY;
}

double ConeRenderer::depth_from_above(const PixelRun& run, int x, const RenderScratch& s, double fallback) const {
  if (!depth_first_ || !run.below_previous) return fallback;
  const std::vector<double>& above = s.settled.above;
  const size_t i = static_cast<size_t>(x);
  if (i >= above.size() || !std::isfinite(above[i])) return fallback;
  return above[i] * kDepthFirstMargin;
}

// The first pass of each cone stops where the pixel above settled (in a block's first row,
// where the left neighbour of the packet's first pixel did).
void ConeRenderer::cull_packet(const PixelRun& run, int x, RenderScratch& s) const {
  constexpr int kBatch = PrimaryPacket::kBatch;
  PrimaryPacket& p = s.packet;
  const int n = std::min(kBatch - x % kBatch, run.x1 - x);
  const double left = depth_from_left(run, x, s);
  ConeFrame limited[kBatch];
  for (int i = 0; i < n; ++i) {
    p.first_depth[i] = depth_from_above(run, x + i, s, left);
    p.cones[i] = camera_.primary_cone(x + i, run.y);
    p.frames[i] = ConeFrame::from(p.cones[i]);
    limited[i] = p.frames[i];
    limited[i].z_far = std::min(limited[i].z_far, p.first_depth[i]);
  }
  p.x0 = x;
  p.n = accel_.primary_candidates(limited, n, p.lists) ? n : 0;
}

void ConeRenderer::render_run(const PixelRun& run, RenderScratch& s, RenderCounters& counters, PixelResult* out,
                              PixelTrace* traces) const {
  s.packet.n = 0;
  // A background block of the Warnock driver: no cone to trace.
  if (run.inherited && run.inherited->empty()) {
    std::fill_n(out, run.x1 - run.x0, background());
    return;
  }
  for (int x = run.x0; x < run.x1; ++x) {
    PixelResult& px = out[x - run.x0];
    PixelTrace* trace = traces ? &traces[x - run.x0] : nullptr;
    if (run.inherited) {
      const Cone cone = camera_.primary_cone(x, run.y);
      px = render_cone(x, cone, ConeFrame::from(cone), {CandidateSource::inherited, *run.inherited}, INFINITY, s,
                       counters, trace);
      continue;
    }
    if (packets_ && !s.packet.holds(x)) cull_packet(run, x, s);
    if (packets_ && s.packet.holds(x)) {
      const int i = x - s.packet.x0;
      px = render_cone(x, s.packet.cones[i], s.packet.frames[i], {CandidateSource::packet, s.packet.lists[i]},
                       s.packet.first_depth[i], s, counters, trace);
      continue;
    }
    const Cone cone = camera_.primary_cone(x, run.y);
    px = render_cone(x, cone, ConeFrame::from(cone), {CandidateSource::culled, {}}, depth_from_left(run, x, s), s,
                     counters, trace);
  }
}

PixelResult ConeRenderer::background() const {
  PixelResult px;
  px.rgb = scene_.background;
  return px;
}

PixelResult ConeRenderer::render_cone(int x, const Cone& cone, const ConeFrame& frame, const CandidateSource& source,
                                      double first_depth, RenderScratch& s, RenderCounters& counters,
                                      PixelTrace* trace) const {
  const TracedCone traced = tracer_.trace(frame, ConeKind::primary, source, first_depth, s.primary, counters);
  if (depth_first_ && source.kind != CandidateSource::inherited) s.settled.settle(x, traced.settled);
  if (trace) {
    trace->cone = cone;
    trace->hits_total = traced.hits_found;
  }
  PixelResult px;
  if (traced.hits_found == 0) {
    px = background();
  } else {
    composite(s.primary.hits, cone, s, counters, px, trace);
  }
  px.primary = traced.work;
  return px;
}

void ConeRenderer::composite(const HitList& hits, const Cone& cone, RenderScratch& s, RenderCounters& counters,
                             PixelResult& px, PixelTrace* trace) const {
  double weights[kMaxHitList];
  px.alpha = composite_weights(hits, o_.composite, weights);
  if (hits.size() > 0) px.depth = hits[0].depth;
  for (int i = 0; i < hits.size(); ++i) {
    const Vec3 toward = normalize(cone.apex() - hits[i].point);
    const Vec3 c = weights[i] > 0 ? shade(hits[i], toward, cone.tan_spread, 0, 1.0, s, counters) : Vec3{};
    px.rgb += c * weights[i];
    if (trace) {
      trace->hits.push_back(hits[i]);
      trace->weights.push_back(weights[i]);
      trace->colors.push_back(c);
    }
  }
  px.rgb += scene_.background * (1.0 - px.alpha);
}

Vec3 ConeRenderer::shade(const ConeHit& h, const Vec3& toward, double rate, int depth, double weight,
                         RenderScratch& s, RenderCounters& counters) const {
  const Material& m = scene_.materials[scene_.material_of(h.prim)];
  const Vec3& view = toward;
  double shine = m.shine;
  if (o_.phong_clamp && scene_.kind(h.prim) == PrimKind::sphere) {
    // The normal turns by footprint / R radians across the footprint on a sphere;
    // flat polygons and planes have a single normal.
    const Sphere& sphere = scene_.spheres[scene_.local_index(h.prim)];
    const double cos_i = std::fabs(dot(h.normal, view));
    const double footprint = h.footprint / std::max(cos_i, 0.05);
    shine = clamp_phong_exponent(m.shine, footprint / sphere.radius);
  }
  const Vec3 base = albedo(scene_, m, h.prim, h.point);
  const Vec3 own = m.emission + ambient(h, m, base, view, s, counters) +
                   reflected(h, m, view, rate, depth, weight, s, counters);
  if (o_.shadow_method == ShadowMethod::ray) {
    const ShadowSamples samples{0, o_.shadow_rays, o_.shadow_rays, point_rotation(h.point)};
    const ShadowRays rays(accel_, h.point, h.prim, o_.shadows, samples, counters);
    return own + shade_phong(scene_, m, base, h.point, h.normal, view, shine, rays);
  }
  const ShadowCones cones(shadows_, h, view, s.shadow, counters);
  return own + shade_phong(scene_, m, base, h.point, h.normal, view, shine, cones);
}

Vec3 ConeRenderer::reflected(const ConeHit& h, const Material& m, const Vec3& toward, double rate, int depth,
                             double weight, RenderScratch& s, RenderCounters& counters) const {
  const double path = reflection_path(m, o_, depth, weight, counters);
  if (!(path > 0)) return {};
  // A sphere's curvature bends the cone (convex seen from outside, concave from inside,
  // where the reflected cone may meet the sphere again); planes and polygons are flat.
  double curvature = 0;
  uint32_t skip = h.prim;
  if (scene_.kind(h.prim) == PrimKind::sphere) {
    const Sphere& sphere = scene_.spheres[scene_.local_index(h.prim)];
    curvature = (sphere.inside_visible ? -1.0 : 1.0) / sphere.radius;
    if (sphere.inside_visible) skip = CandidateSource::kNone;
  }
  Beam out = reflect_beam({h.point, -toward, h.footprint, rate}, h.normal, curvature, m.reflect_spread);
  if (out.rate < 0) {
    // Up to its focus, a converging cone's hits would come farthest from its apex first,
    // which the tracer does not order yet: for now a parallel beam of the same width.
    ++counters.reflections_converging;
    out.rate = 0;
  }
  Cone c = beam_cones(out, INFINITY, max_apex_).part[0].cone;
  // From the surface on (the shadow rays' offset): the mirror itself is skipped, what
  // else lies within the footprint hides part of the beam. Starting where the start disk
  // clears the tangent plane instead (width tan r along the axis) loses whole hits at
  // grazing angles: a plane's representative point may lie nearer than that start while
  // most of its part of the cone lies beyond.
  c.t_min = shadow_ray_offset(h.point);
  if (s.bounce.size() < static_cast<size_t>(o_.bounces)) s.bounce.resize(static_cast<size_t>(o_.bounces));
  ConeScratch& cs = s.bounce[static_cast<size_t>(depth)];
  const TracedCone traced = tracer_.trace(ConeFrame::from(c), ConeKind::reflection,
                                          {CandidateSource::culled, {}, skip}, INFINITY, cs, counters);
  Vec3 seen = scene_.background;
  if (traced.hits_found > 0) {
    double weights[kMaxHitList];
    const double alpha = composite_weights(cs.hits, o_.composite, weights);
    seen = scene_.background * (1.0 - alpha);
    const Vec3 apex = c.apex();
    for (int i = 0; i < cs.hits.size(); ++i) {
      if (!(weights[i] > 0)) continue;
      const ConeHit& hit = cs.hits[i];
      seen += shade(hit, normalize(apex - hit.point), c.tan_spread, depth + 1, path, s, counters) * weights[i];
    }
  }
  return seen * m.reflect;
}

Vec3 ConeRenderer::ambient(const ConeHit& h, const Material& m, const Vec3& base, const Vec3& view, RenderScratch& s,
                           RenderCounters& counters) const {
  if (!ambient_enabled_ || !(m.kd > 0)) return {};
  if (o_.ambient == AmbientMethod::constant) return ambient_reflected(m, base, scene_.ambient);
  return ambient_reflected(m, base, ambient_by_cones(ambient_, h, view, s.ambient, counters));
}

std::unique_ptr<PixelRenderer> make_pixel_renderer(const RenderSetup& setup) {
  if (setup.options.mode == RenderMode::cone) return std::make_unique<ConeRenderer>(setup);
  return make_ray_renderer(setup);
}

}  // namespace ct
