#include "shading/ambient_cones.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "shading/ambient.h"
#include "shading/composite.h"
#include "shading/shadow_rays.h"

namespace ct {

namespace {
// As shadow cones' (shadow_cones.cpp): projections below this are taken as this.
constexpr double kMinCosine = 0.05;
// The ring's cones stop this short of the horizon (radians).
constexpr double kHorizonMargin = 1e-6;
}  // namespace

std::vector<AmbientCone> ambient_cone_layout(int n) {
  n = std::max(n, 2);
  std::vector<AmbientCone> cones;
  const double inv_n = 1.0 / n;
  const double cap = std::asin(std::sqrt(inv_n));
  cones.push_back({{0, 0, 1}, std::tan(cap), inv_n});
  const int ring = n - 1;
  const double half = std::acos(1.0 - std::cos(cap) / ring);
  const double polar = std::min(std::asin(std::sqrt(0.5 * (1.0 + inv_n))), 0.5 * M_PI - half - kHorizonMargin);
  for (int k = 0; k < ring; ++k) {
    const double phi = 2.0 * M_PI * (k + 0.5) / ring;
    const Vec3 axis{std::sin(polar) * std::cos(phi), std::sin(polar) * std::sin(phi), std::cos(polar)};
    cones.push_back({axis, std::tan(half), inv_n});
  }
  return cones;
}

AmbientConeSetup::AmbientConeSetup(const Scene& scene_, const ConeTracer& tracer_, const RenderOptions& o_)
    : scene(scene_), tracer(tracer_), o(o_), layout(ambient_cone_layout(o_.ambient_cones)),
      distance(ambient_distance(scene_, o_)) {}

namespace {

// `hits` without the lights' emitters (sky to ambient light, see ambient.h), in `kept`
// where there are any.
const HitList& without_emitters(const Scene& scene, const HitList& hits, std::optional<HitList>& kept) {
  int i = 0;
  while (i < hits.size() && !is_light_emitter(scene, hits[i].prim)) ++i;
  if (i == hits.size()) return hits;
  kept.emplace(hits.capacity());
  for (int j = 0; j < hits.size(); ++j)
    if (!is_light_emitter(scene, hits[j].prim)) kept->insert(hits[j]);
  return *kept;
}

// The radiance through one cone (see ambient_cones.h).
Vec3 through_cone(const AmbientConeSetup& setup, const ConeHit& hit, const Vec3& axis, double tan_a, double cos_v,
                  ConeScratch& scratch, RenderCounters& counters) {
  const Scene& scene = setup.scene;
  const double cos_l = std::clamp(dot(hit.normal, axis), kMinCosine, 1.0);
  const double r0 = hit.footprint * std::sqrt(std::clamp(hit.coverage, 0.0, 1.0) * cos_l / cos_v);
  const double sin_l = std::sqrt(std::max(0.0, 1.0 - cos_l * cos_l));
  const double clearance = shadow_ray_offset(hit.point) + r0 * sin_l / cos_l;
  const double z_point = r0 / tan_a;  // the start disk's depth from the apex
  Cone c;
  c.origin = hit.point - axis * z_point;
  c.dir = axis;
  c.tan_spread = tan_a;
  c.t_min = z_point + clearance;
  c.t_max = z_point + setup.distance;
  if (!(c.t_max > c.t_min)) {
    ++counters.ambient_cones_clear;
    return scene.ambient;
  }
  const TracedCone traced = setup.tracer.trace(ConeFrame::from(c), ConeKind::ambient,
                                               {CandidateSource::culled, {}, hit.prim}, INFINITY, scratch, counters);
  if (traced.work.candidates == 0) ++counters.ambient_empty_culls;
  std::optional<HitList> scratch_list;
  if (traced.hits_found == 0) {
    ++counters.ambient_cones_clear;
    return scene.ambient;
  }
  const HitList& hits = without_emitters(scene, scratch.hits, scratch_list);
  const double through = composite_transmittance(scene, hits, setup.o.composite);
  double weights[kMaxHitList];
  const double seen = composite_weights(hits, setup.o.composite, weights);
  Vec3 back;
  for (int i = 0; i < hits.size(); ++i)
    if (weights[i] > 0) back += occluder_radiance(scene, hits[i].prim, hits[i].point) * weights[i];
  if (seen > 0) back = back / seen;
  return scene.ambient * through + back * (1.0 - through);
}

}  // namespace

Vec3 ambient_by_cones(const AmbientConeSetup& setup, const ConeHit& hit, const Vec3& view, ConeScratch& scratch,
                      RenderCounters& counters) {
  const Frame f = Frame::from_w(hit.normal);
  const double cos_v = std::clamp(std::fabs(dot(hit.normal, view)), kMinCosine, 1.0);
  Vec3 sum;
  for (const AmbientCone& a : setup.layout)
    sum += through_cone(setup, hit, f.to_world(a.axis), a.tan_a, cos_v, scratch, counters) * a.weight;
  return sum;
}

}  // namespace ct
