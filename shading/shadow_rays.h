// Hard shadows from point lights: one shadow ray from the representative point to the
// light. Spherical lights and shadow cones (fuzzy shadows) plug in behind the same
// LightVisibility interface in a later stage.
#pragma once

#include <cmath>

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

class ShadowRays final : public LightVisibility {
 public:
  ShadowRays(const Accel& accel, uint32_t self, bool enabled, RenderCounters& counters)
      : accel_(accel), self_(self), enabled_(enabled), counters_(counters) {}

  double visibility(const Light& light, const Vec3& point, const Vec3& normal) const override {
    if (!enabled_ || !light.casts_shadows) return 1.0;
    const Vec3 d = light.position - point;
    const double dist = length(d);
    Ray ray{point, d / dist, shadow_ray_offset(point), dist};
    ++counters_.shadow_rays;
    return accel_.ray_occluded(ray, self_, &counters_.ray_tests) ? 0.0 : 1.0;
  }

 private:
  const Accel& accel_;
  uint32_t self_;
  bool enabled_;
  RenderCounters& counters_;
};

}  // namespace ct
