#include "shading/light_sample.h"

#include <algorithm>
#include <cmath>

namespace ct {

LightSample sample_light(const Light& light, const Vec3& point) {
  LightSample s;
  if (light.type == LightType::directional) {
    s.dir = -light.direction;
    s.distance = INFINITY;
    s.peak = light.color;
    return s;
  }
  const Vec3 to = light.position - point;
  s.distance = length(to);
  s.dir = s.distance > 0 ? to / s.distance : Vec3{0, 0, 1};
  if (light.type == LightType::point) {
    s.peak = light.falloff ? light.color / std::max(s.distance * s.distance, 1e-300) : light.color;
    return s;
  }
  if (!(s.distance > light.radius)) {
    // Inside the emitter every direction sees it: radiance times pi.
    s.inside = true;
    s.sin_a = 1;
    s.peak = light.color * M_PI;
    return s;
  }
  s.sin_a = light.radius / s.distance;
  s.peak = light.color * (M_PI * s.sin_a * s.sin_a);
  return s;
}

// The sphere's form factor clipped by the horizon, with x = cot(a): where the cap straddles
// the horizon (|cos beta| < sin a),
//   F = [cos(b) acos(y) - x sin(b) sqrt(1 - y^2)] sin^2(a) / pi + atan(sin(b) sqrt(1 - y^2) / x) / pi,
// y = -x cot(b). It meets cos(b) sin^2(a) at cos(b) = sin(a) (y = -1) and 0 at
// cos(b) = -sin(a) (y = 1). tests/unit/shading/test_light_sample.cpp checks it against a
// numerical integration over the cap.
double sphere_form_factor(double cos_beta, double sin_a) {
  sin_a = std::clamp(sin_a, 0.0, 1.0);
  cos_beta = std::clamp(cos_beta, -1.0, 1.0);
  if (cos_beta >= sin_a) return cos_beta * sin_a * sin_a;
  if (cos_beta <= -sin_a) return 0.0;
  const double sin_beta = std::sqrt(std::max(0.0, 1.0 - cos_beta * cos_beta));
  const double cos_a = std::sqrt(std::max(0.0, 1.0 - sin_a * sin_a));
  if (!(cos_a > 0)) return 0.5 * (1.0 + cos_beta);  // a hemisphere-sized light: half the sky
  const double x = cos_a / sin_a;
  const double y = std::clamp(-x * cos_beta / sin_beta, -1.0, 1.0);
  const double root = sin_beta * std::sqrt(std::max(0.0, 1.0 - y * y));
  const double f = ((cos_beta * std::acos(y) - x * root) * sin_a * sin_a + std::atan(root / x)) / M_PI;
  return std::clamp(f, 0.0, 1.0);
}

double cosine_factor(const LightSample& s, const Vec3& normal) {
  const double c = dot(normal, s.dir);
  if (s.inside) return 1.0;
  if (s.sin_a <= 0) return std::max(c, 0.0);
  return sphere_form_factor(c, s.sin_a) / (s.sin_a * s.sin_a);
}

}  // namespace ct
