// Phong shading, as NFF asks: Kd * albedo * (N.L) + Ks * (R.V)^shine, times each light's
// irradiance (shading/light_sample.h: the cosine law for points, the horizon-clipped form
// factor for spheres) and its visible fraction (shadow rays or shadow cones).
#pragma once

#include "core/scene.h"
#include "core/vec3.h"
#include "shading/light_sample.h"

namespace ct {

// Visibility of one light from the shading point, in [0, 1]: the fraction of it that
// nothing between covers. The point and what else it needs are the implementation's.
class LightVisibility {
 public:
  virtual ~LightVisibility() = default;
  virtual double visibility(const Light& light, const LightSample& sample) const = 0;
  // The light lies wholly below the surface's horizon: nothing was traced toward it.
  virtual void faces_away(const Light&) const {}
};

// `albedo` is the diffuse colour at the point (shading/texture.h: m.color or its texture's).
// `view` is the unit direction from the point toward the viewer; `normal` faces it.
// `shine` is the (possibly clamped) Phong exponent. A material's emission is not included.
Vec3 shade_phong(const Scene& scene, const Material& m, const Vec3& albedo, const Vec3& point, const Vec3& normal,
                 const Vec3& view, double shine, const LightVisibility& vis);

// The paper's representative-point rule for highlights: when the normal varies by
// `normal_spread` radians across the cone's footprint, a lobe narrower than the spread
// aliases. cos^n falls to one half at about 1.18 / sqrt(n) radians; the reflected
// direction sweeps twice the normal spread, so n is clamped to (1.18 / (2 spread))^2.
double clamp_phong_exponent(double shine, double normal_spread);

}  // namespace ct
