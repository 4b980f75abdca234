// Shadows by rays: from the shading point toward the light, one ray for a point or a
// directional light, `count` rays spread uniformly in solid angle over the cap a spherical
// light subtends (stratified: a sunflower spiral, its indices shuffled so that it does not
// follow the primary rays' spiral). The visible fraction of the rays is the light's
// visibility: ray mode's twin of shadow cones, and at many rays their reference.
#pragma once

#include <cmath>
#include <cstdint>

#include "accel/accel.h"
#include "shading/phong.h"
#include "shading/render_counters.h"

namespace ct {

// Shadow rays start a hair away from the surface, 1e-6 of the point's largest coordinate:
// on a tessellated curved surface the neighbouring facet rises above the shading point's
// plane and would otherwise shadow a sliver next to every shared edge (the shadow
// terminator problem), and Embree, tracing in float, needs that much anyway. Brute force
// uses the same offset, so both agree.
inline double shadow_ray_offset(const Vec3& p) {
  return 1e-6 * std::fmax(std::fabs(p.x), std::fmax(std::fabs(p.y), std::fabs(p.z)));
}

// Which of a pixel's shadow samples one hit takes: rays [first, first + count) of `total`
// spread over the light, the spiral turned by `rotation` radians. Ray mode's k-th primary
// ray of N takes [s count, (s + 1) count) of N count, s its stratum (StrataShuffle,
// shading/strata_pairing.h), so that the pixel's rays together cover the light stratified.
struct ShadowSamples {
  int first = 0, count = 1, total = 1;
  double rotation = 0;
};

// A rotation of the sample spiral from a point's coordinates (deterministic).
double point_rotation(const Vec3& p);

// Unit direction of shadow sample `index` of `total` over the cap of half angle a around
// `axis` (sin_a = sin a), uniform in solid angle.
Vec3 cap_sample(const Vec3& axis, double sin_a, int index, int total, double rotation);

// What a shadow ray from `ray.origin` lets through: 0 at the first opaque occluder,
// otherwise the product of the transmittances it passes (a sphere once, as a shadow cone's
// coverage counts it once; `self`, the surface the ray leaves, not at all).
double ray_transmittance(const Scene& scene, const Accel& accel, Ray ray, uint32_t self, uint64_t* tests);

// `see_through`: the scene when some material is transmissive (its occluders attenuate by
// ray_transmittance), null when all are opaque (one occlusion query per ray).
class ShadowRays final : public LightVisibility {
 public:
  ShadowRays(const Accel& accel, const Vec3& point, uint32_t self, bool enabled, const ShadowSamples& samples,
             RenderCounters& counters, const Scene* see_through = nullptr)
      : accel_(accel), point_(point), self_(self), enabled_(enabled), samples_(samples), counters_(counters),
        see_through_(see_through) {}

  double visibility(const Light& light, const LightSample& s) const override;
  void faces_away(const Light& light) const override {
    if (enabled_ && light.casts_shadows) ++counters_.shadows_facing_away;
  }

 private:
  const Accel& accel_;
  Vec3 point_;
  uint32_t self_;
  bool enabled_;
  ShadowSamples samples_;
  RenderCounters& counters_;
  const Scene* see_through_;
};

}  // namespace ct
