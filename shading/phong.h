// Phong shading under point lights, as NFF asks: Kd * albedo * (N.L) + Ks * (R.V)^shine,
// times the light's colour and its visibility.
#pragma once

#include "core/scene.h"
#include "core/vec3.h"

namespace ct {

// Visibility of one light from the shading point, in [0, 1] (hard shadows: 0 or 1).
class LightVisibility {
 public:
  virtual ~LightVisibility() = default;
  virtual double visibility(const Light& light, const Vec3& point, const Vec3& normal) const = 0;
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
