#include "shading/shadow_cones.h"

#include <algorithm>
#include <cmath>

#include "shading/composite.h"

namespace ct {

namespace {

// Lights that subtend more than this (80 degrees) are traced as if they subtended this:
// the coverage kernels need a half angle below pi/2.
constexpr double kMaxShadowSin = 0.9848;
// Below this ratio of their difference to the larger, the two disks are taken as unequal by
// this much, so that the apex lies at most 1e4 light distances away (doubles keep a
// footprint's width at that depth to 1e-8 of it).
constexpr double kMinDiskContrast = 1e-4;
constexpr double kMinShadowTan = 1e-10;
constexpr double kMinCosine = 0.05;

Vec3 geometric_normal(const Scene& scene, const ConeHit& h, const Vec3& view) {
  const Vec3 n = scene.visit(h.prim, Overloaded{[&](const Sphere&) { return h.normal; },
                                                [](const Polygon& p) { return p.normal; },
                                                [](const Plane& p) { return p.normal; }});
  return dot(n, view) < 0 ? -n : n;
}

}  // namespace

ShadowShape shadow_cone(const ShadowStart& start, const LightSample& s, double light_radius, double far,
                        ShadowCone* out, double start_radius) {
  const Vec3& l = s.dir;
  const bool directional = !std::isfinite(s.distance);
  const double d = directional ? far : s.distance;
  const double radius = directional ? 0.0 : light_radius;
  const double cos_l = dot(start.normal, l);
  const double proj_l = std::clamp(std::fabs(cos_l), kMinCosine, 1.0);
  const double proj_v = std::clamp(std::fabs(dot(start.normal, start.view)), kMinCosine, 1.0);
  out->footprint_radius = start.footprint * std::sqrt(std::clamp(start.coverage, 0.0, 1.0) * proj_l / proj_v);
  const double r0 = start_radius >= 0 ? start_radius : out->footprint_radius;
  double clearance = shadow_ray_offset(start.point);
  if (cos_l > 0) clearance += r0 * std::sqrt(std::max(0.0, 1.0 - cos_l * cos_l)) / std::max(cos_l, kMinCosine);
  const double reach = d - radius;  // to the light's near side
  clearance = std::min(clearance, 0.5 * reach);
  const double sin_a = std::min(s.sin_a, kMaxShadowSin);
  double r1 = radius > 0 ? d * sin_a / std::sqrt(1.0 - sin_a * sin_a) : 0.0;
  out->light_disk = r1;
  out->length = d;
  const double larger = std::max(r0, r1);
  if (std::fabs(r1 - r0) <= kMinDiskContrast * larger) r1 = larger * (1 + kMinDiskContrast);
  const double tan_a = std::fabs(r1 - r0) / d;
  if (!(tan_a >= kMinShadowTan)) return ShadowShape::ray;
  Cone c;
  c.tan_spread = tan_a;
  const double z_point = r0 / tan_a;  // the start disk's depth from the apex
  out->start_depth = z_point;
  out->widens = r1 > r0;
  if (out->widens) {
    c.origin = start.point - l * z_point;
    c.dir = l;
    c.t_min = z_point + clearance;
    c.t_max = z_point + reach * (1 - 1e-9);
  } else {
    c.origin = start.point + l * z_point;
    c.dir = -l;
    c.t_min = std::max(0.0, z_point - reach * (1 - 1e-9));
    c.t_max = z_point - clearance;
  }
  if (!(c.t_max > c.t_min)) return ShadowShape::unoccludable;
  out->frame = ConeFrame::from(c);
  return ShadowShape::cone;
}

double matched_start_radius(const ShadowCone& cone, double depth) {
  const double t = cone.widens ? depth - cone.start_depth : cone.start_depth - depth;
  const double u = std::clamp(t / cone.length, 0.0, 1.0);
  if (!(u < 1)) return cone.footprint_radius;
  const double a = cone.footprint_radius * (1 - u), b = cone.light_disk * u;
  return (std::sqrt(a * a + b * b) - b) / (1 - u);
}

ShadowConeSetup::ShadowConeSetup(const Scene& scene_, const ConeTracer& tracer_, const RenderOptions& o_)
    : scene(scene_), tracer(tracer_), o(o_), see_through(scene_.any_transmissive() ? &scene_ : nullptr) {
  const Box3 b = scene.finite_bounds();
  if (!b.empty()) {
    center = b.center();
    extent = std::max(1.0, length(b.extent()));
  }
}

ShadowCones::ShadowCones(const ShadowConeSetup& setup, const ConeHit& hit, const Vec3& view, ShadowScratch& scratch,
                         RenderCounters& counters)
    : setup_(setup), hit_(hit), scratch_(scratch), counters_(counters),
      ray_(setup.tracer.accel(), hit.point, hit.prim, setup.o.shadows, {}, counters, setup.see_through) {
  start_.point = hit.point;
  start_.normal = geometric_normal(setup.scene, hit, view);
  start_.view = view;
  start_.footprint = hit.footprint;
  start_.coverage = hit.coverage;
}

double ShadowCones::visibility(const Light& light, const LightSample& s) const {
  const double v = visibility_of(light, s);
  saw_part_ = saw_part_ || (v > 1e-6 && v < 1 - 1e-6);
  return v;
}

double ShadowCones::visibility_of(const Light& light, const LightSample& s) const {
  if (!setup_.o.shadows || !light.casts_shadows) return 1.0;
  if (s.inside) return 1.0;  // inside the emitter: nothing lies between
  const Scene& scene = setup_.scene;
  // The surface the cone leaves is not a candidate. A polygon or a plane hides only what
  // lies below its horizon, which the light's form factor has clipped already
  // (cosine_factor); a sphere likewise, and the cone's apex may lie inside it (behind the
  // point), where its coverage would be all. Seen from inside, a sphere hides every
  // light outside it.
  if (scene.kind(hit_.prim) == PrimKind::sphere) {
    const Sphere& sp = scene.spheres[scene.local_index(hit_.prim)];
    if (sp.inside_visible && (light.type == LightType::directional || length(light.position - sp.center) > sp.radius))
      return 0.0;
  }
  // A directional light's cone closes on a point this far away.
  const double far = 1e3 * (setup_.extent + length(hit_.point - setup_.center));
  ShadowCone cone;
  switch (shadow_cone(start_, s, light.radius, far, &cone)) {
    case ShadowShape::ray: return ray_.visibility(light, s);
    case ShadowShape::unoccludable: ++counters_.shadow_cones_clear; return 1.0;
    case ShadowShape::cone: break;
  }
  ConeScratch& cs = scratch_.cone;
  TracedCone traced = setup_.tracer.trace(cone.frame, ConeKind::shadow,
                                          {CandidateSource::culled, {}, hit_.prim, light.emitter}, INFINITY, cs,
                                          counters_);
  if (traced.work.candidates == 0) ++counters_.shadow_empty_culls;
  if (traced.hits_found == 0) {
    ++counters_.shadow_cones_clear;
    return 1.0;
  }
  // The frustum is right at both ends; between, its cross-section is the sum of the
  // footprint's and the light's radii there, while the lines from the footprint to the
  // light spread as the two disks' convolution, whose radius (by its second moment) is
  // their root sum of squares. Where the light is a sphere, the cone is traced again from a
  // narrower start that gives that radius at the nearest occluder, over the candidates
  // the first (wider) cone found.
  if (cone.light_disk > 0 && cone.footprint_radius > 0) {
    const double r0 = matched_start_radius(cone, cs.hits[0].depth);
    ShadowCone matched;
    if (r0 < cone.footprint_radius * (1 - 1e-3) &&
        shadow_cone(start_, s, light.radius, far, &matched, r0) == ShadowShape::cone) {
      scratch_.candidates.assign(cs.arrived.begin(), cs.arrived.end());
      ++counters_.shadow_cones_matched;
      traced = setup_.tracer.trace(matched.frame, ConeKind::shadow,
                                   {CandidateSource::inherited, scratch_.candidates, hit_.prim, light.emitter},
                                   INFINITY, cs, counters_);
      if (traced.hits_found == 0) return 1.0;
    }
  }
  return composite_transmittance(scene, cs.hits, setup_.o.composite);
}

}  // namespace ct
