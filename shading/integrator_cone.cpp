#include <algorithm>
#include <cmath>

#include "core/geometry/cone_optics.h"
#include "core/limits.h"
#include "shading/ambient.h"
#include "shading/cone_renderer.h"
#include "shading/hybrid_counters.h"
#include "shading/light_sample.h"
#include "shading/phong.h"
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
      max_apex_(1e4 * shadows_.extent), see_through_(setup.scene.any_transmissive() ? &setup.scene : nullptr),
      hybrid_(setup.options.mode == RenderMode::hybrid) {}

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
  const uint64_t overflows = counters.hitlist_overflows;
  const TracedCone traced = tracer_.trace(frame, ConeKind::primary, source, first_depth, s.primary, counters);
  s.secondary_left = kMaxSecondaryCones;
  s.unsure = 0;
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
    if (hybrid_ && counters.hitlist_overflows > overflows) s.unsure |= kUnsureOverflow;
  }
  px.primary = traced.work;
  px.unsure = s.unsure;
  return px;
}

void ConeRenderer::composite(const HitList& hits, const Cone& cone, RenderScratch& s, RenderCounters& counters,
                             PixelResult& px, PixelTrace* trace) const {
  double weights[kMaxHitList];
  px.alpha = composite_weights(hits, o_.composite, weights);
  if (hits.size() > 0) px.depth = hits[0].depth;
  for (int i = 0; i < hits.size(); ++i) {
    const Vec3 toward = normalize(cone.apex() - hits[i].point);
    const Vec3 c = weights[i] > 0 ? shade(hits[i], toward, cone.tan_spread, PathState{}, s, counters) : Vec3{};
    px.rgb += c * weights[i];
    if (trace) {
      trace->hits.push_back(hits[i]);
      trace->weights.push_back(weights[i]);
      trace->colors.push_back(c);
    }
  }
  px.rgb += scene_.background * (1.0 - px.alpha);
  if (hybrid_) {
    int visible = 0;
    for (int i = 0; i < hits.size(); ++i) visible += weights[i] > 0;
    if (visible > 1 || px.alpha < 1 - 1e-9) s.unsure |= kUnsureEdge;
  }
}

Vec3 ConeRenderer::shade(const ConeHit& h, const Vec3& toward, double rate, const PathState& path, RenderScratch& s,
                         RenderCounters& counters) const {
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
  if (hybrid_) s.unsure |= unsure_of_shading(h, m, view);
  const Vec3 own = m.emission + ambient(h, m, base, view, s, counters) +
                   secondary(h, m, view, rate, path, s, counters);
  if (o_.shadow_method == ShadowMethod::ray) {
    const ShadowSamples samples{0, o_.shadow_rays, o_.shadow_rays, point_rotation(h.point)};
    const ShadowRays rays(accel_, h.point, h.prim, o_.shadows, samples, counters, see_through_);
    return own + shade_phong(scene_, m, base, h.point, h.normal, view, shine, rays);
  }
  const ShadowCones cones(shadows_, h, view, s.shadow, counters);
  const Vec3 lit = shade_phong(scene_, m, base, h.point, h.normal, view, shine, cones);
  if (cones.saw_part_of_a_light()) s.unsure |= kUnsurePenumbra;
  return own + lit;
}

// The shading that one representative point may get wrong for the whole footprint: a
// checker edge inside it, a light near the horizon of some normal a sphere turns through
// across it (the footprint's radius over the sphere's, widened by the light's own angular
// radius), or a highlight whose lobe (about 2 / sqrt(shine + 1) wide) is narrower than
// the turn of the mirror direction (twice the normal's) and whose peak lies within that
// turn and the lobe of the view, which one point samples (or, clamped, spreads) wrongly.
uint32_t ConeRenderer::unsure_of_shading(const ConeHit& h, const Material& m, const Vec3& view) const {
  uint32_t bits = 0;
  const double cos_i = std::max(std::fabs(dot(h.normal, view)), 0.05);
  const double reach = h.footprint / cos_i;  // the footprint's longest radius on the surface
  const bool checks = m.checker && (m.checker->colors[0].x != m.checker->colors[1].x ||
                                    m.checker->colors[0].y != m.checker->colors[1].y ||
                                    m.checker->colors[0].z != m.checker->colors[1].z);
  if (checks && scene_.kind(h.prim) != PrimKind::sphere) {
    const Vec3& n = scene_.kind(h.prim) == PrimKind::plane ? scene_.planes[scene_.local_index(h.prim)].normal
                                                           : scene_.polygons[scene_.local_index(h.prim)].normal;
    const PlaneAxes axes = checker_axes(n);
    const double size = m.checker->size;
    const double a = dot(h.point, axes.u) / size, b = dot(h.point, axes.v) / size;
    const double to_edge = std::min({a - std::floor(a), std::ceil(a) - a, b - std::floor(b), std::ceil(b) - b}) *
                           size;
    if (to_edge < reach) bits |= kUnsureTexture;
  }
  if (scene_.kind(h.prim) == PrimKind::sphere && m.kd > 0) {
    const double turn = std::min(reach / scene_.spheres[scene_.local_index(h.prim)].radius, M_PI / 2);
    for (const Light& light : scene_.lights) {
      const LightSample ls = sample_light(light, h.point);
      if (!(ls.distance > 0) || ls.inside) continue;
      const double below_horizon = std::asin(std::clamp(dot(h.normal, ls.dir), -1.0, 1.0));
      if (std::fabs(below_horizon) < turn + std::asin(std::min(ls.sin_a, 1.0))) bits |= kUnsureTerminator;
      const double lobe = 2 / std::sqrt(m.shine + 1);
      if (m.ks > 0 && lobe < 2 * turn) {
        const Vec3 r = h.normal * (2.0 * dot(h.normal, ls.dir)) - ls.dir;
        const double off_peak = std::acos(std::clamp(dot(r, view), -1.0, 1.0));
        if (off_peak < 2 * turn + lobe) bits |= kUnsureHighlight;
      }
    }
  }
  return bits;
}

Vec3 ConeRenderer::secondary(const ConeHit& h, const Material& m, const Vec3& toward, double rate,
                             const PathState& path, RenderScratch& s, RenderCounters& counters) const {
  const SecondaryPaths p = secondary_paths(m, scene_.material_of(h.prim), std::fabs(dot(h.normal, toward)), path, o_,
                                           counters);
  if (p.count() == 0) return {};
  if (s.secondary_left < p.count()) {
    ++counters.secondary_over_budget;
    return {};
  }
  s.secondary_left -= p.count();
  s.unsure |= kUnsureSecondary;
  // A sphere's curvature bends the cone (convex seen from outside, concave from inside);
  // planes and polygons are flat.
  const Vec3 dir = -toward;
  const double curvature = scene_.kind(h.prim) == PrimKind::sphere
                               ? sphere_curvature(scene_.spheres[scene_.local_index(h.prim)], h.point, dir)
                               : 0.0;
  const Beam in{h.point, dir, h.footprint, rate};
  Vec3 out;
  if (p.reflected > 0) {
    const Beam b = reflect_beam(in, h.normal, curvature, m.reflect_spread);
    out += follow_beam(b, ConeKind::reflection, h, {path.depth + 1, p.reflected, path.medium}, s, counters) *
           p.split.reflect;
  }
  if (p.refracted > 0) {
    if (const std::optional<Beam> b = refract_beam(in, h.normal, curvature, p.split.n_in, p.split.n_out,
                                                   m.transmit_spread))
      out += follow_beam(*b, ConeKind::refraction, h, {path.depth + 1, p.refracted, p.split.beyond}, s, counters) *
             p.split.transmit;
  }
  return out;
}

Vec3 ConeRenderer::follow_beam(Beam beam, ConeKind kind, const ConeHit& h, const PathState& next, RenderScratch& s,
                               RenderCounters& counters) const {
  // A beam that heads into the sphere it leaves (refracted into a ball, or reflected inside
  // one) crosses to the sphere's far side, where the axis leaves it; the ball's own
  // coverage from the apex would be that of its near side. A sphere seen only from inside
  // may show itself to its reflection; any other surface cannot.
  uint32_t skip = h.prim;
  const Sphere* crossing = nullptr;
  if (scene_.kind(h.prim) == PrimKind::sphere) {
    const Sphere& sphere = scene_.spheres[scene_.local_index(h.prim)];
    if (sphere.inside_visible) skip = CandidateSource::kNone;
    else if (dot(beam.dir, h.point - sphere.center) < 0)
      crossing = &sphere;
  }
  // One scratch per level, all made at the first (a deeper level must not move the
  // vector while a shallower one's list is being shaded).
  if (s.bounce.size() < static_cast<size_t>(o_.bounces)) s.bounce.resize(static_cast<size_t>(o_.bounces));
  ConeScratch& cs = s.bounce[static_cast<size_t>(next.depth - 1)];
  const BeamCones parts = beam_cones(beam, INFINITY, max_apex_);
  const bool converging = parts.part[0].reversed;
  if (converging)
    ++(kind == ConeKind::reflection ? counters.reflections_converging : counters.refractions_converging);
  // Up to the focus the cone narrows, its hits coming farthest from its apex first, which
  // the tracer does not order: that stretch is traced as a parallel beam of the width the
  // beam has at the surface (its widest), and past the focus the diverging cone from it.
  // From the surface on (the shadow rays' offset): the surface itself is skipped, what
  // else lies within the footprint hides part of the beam. Starting where the start disk
  // clears the tangent plane instead (width tan r along the axis) loses whole hits at
  // grazing angles: a plane's representative point may lie nearer than that start while
  // most of its part of the cone lies beyond.
  Cone near = converging ? beam_cones({beam.point, beam.dir, beam.width, 0}, INFINITY, max_apex_).part[0].cone
                         : parts.part[0].cone;
  const double focus = converging ? beam.width / -beam.rate : INFINITY;
  near.t_min = shadow_ray_offset(h.point);
  near.t_max = focus;
  if (!(near.t_max > near.t_min)) near.t_max = near.t_min;  // the focus on the surface: nothing before it
  tracer_.trace(ConeFrame::from(near), kind, {CandidateSource::culled, {}, skip}, INFINITY, cs, counters);
  const Vec3 apex = near.apex();
  if (crossing) {
    // What lies inside the ball in front of the exit, then the exit over the rest of the
    // beam (`all` is free once the list is built), reached with the beam's own width and
    // rate there (past a focus inside the ball, diverging again).
    const Vec3 oc = h.point - crossing->center;
    const double chord = std::max(0.0, -2 * dot(beam.dir, oc));
    ConeHit exit;
    exit.prim = h.prim;
    exit.point = h.point + beam.dir * chord;
    exit.normal = normalize(crossing->center - exit.point);
    exit.depth = length(exit.point - apex);
    exit.coverage = 1;
    exit.mask = kFullMask;
    const double width_there = beam.width + beam.rate * chord;
    exit.footprint = std::fabs(width_there);
    cs.all.clear();
    for (int i = 0; i < cs.hits.size() && cs.all.size() + 1 < static_cast<size_t>(kMaxHitList); ++i)
      if (length(cs.hits[i].point - crossing->center) < crossing->radius && cs.hits[i].depth < exit.depth)
        cs.all.push_back(cs.hits[i]);
    double weights[kMaxHitList];
    HitList& inside = cs.hits;
    inside.reset(static_cast<int>(cs.all.size()));
    inside.assign_sorted(cs.all.data(), cs.all.size());
    const double alpha = composite_weights(inside, o_.composite, weights);
    Vec3 seen;
    for (int i = 0; i < inside.size(); ++i)
      if (weights[i] > 0)
        seen += shade(inside[i], -beam.dir, near.tan_spread, share(next, weights[i]), s, counters) * weights[i];
    const double rate_there = width_there < 0 ? -beam.rate : beam.rate;
    return seen + shade(exit, -beam.dir, rate_there, share(next, 1.0 - alpha), s, counters) * (1.0 - alpha);
  }
  double alpha = 0;
  const Vec3 seen = shade_list(cs.hits, apex, converging ? beam.rate : near.tan_spread, next, &alpha, s, counters);
  if (!converging || alpha >= 1) return seen + scene_.background * (1.0 - alpha);
  // Past the focus (what the beam's sight lines see there comes turned half a turn about
  // the axis; the two stretches composite by their coverage alone).
  const Cone& past = parts.part[1].cone;
  tracer_.trace(ConeFrame::from(past), kind, {CandidateSource::culled, {}, skip}, INFINITY, cs, counters);
  double beyond = 0;
  const Vec3 far = shade_list(cs.hits, past.apex(), past.tan_spread, share(next, 1.0 - alpha), &beyond, s, counters);
  return seen + (far + scene_.background * (1.0 - beyond)) * (1.0 - alpha);
}

Vec3 ConeRenderer::shade_list(const HitList& hits, const Vec3& apex, double rate, const PathState& next,
                              double* alpha, RenderScratch& s, RenderCounters& counters) const {
  double weights[kMaxHitList];
  *alpha = composite_weights(hits, o_.composite, weights);
  Vec3 seen;
  for (int i = 0; i < hits.size(); ++i)
    if (weights[i] > 0)
      seen += shade(hits[i], normalize(apex - hits[i].point), rate, share(next, weights[i]), s, counters) *
              weights[i];
  return seen;
}

Vec3 ConeRenderer::ambient(const ConeHit& h, const Material& m, const Vec3& base, const Vec3& view, RenderScratch& s,
                           RenderCounters& counters) const {
  if (!ambient_enabled_ || !(m.kd > 0)) return {};
  if (o_.ambient == AmbientMethod::constant) return ambient_reflected(m, base, scene_.ambient);
  return ambient_reflected(m, base, ambient_by_cones(ambient_, h, view, s.ambient, counters));
}

std::unique_ptr<PixelRenderer> make_pixel_renderer(const RenderSetup& setup) {
  if (setup.options.mode == RenderMode::ray) return make_ray_renderer(setup);
  return std::make_unique<ConeRenderer>(setup);
}

}  // namespace ct
