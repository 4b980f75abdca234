#include "shading/phong.h"

#include <algorithm>
#include <cmath>

namespace ct {

double clamp_phong_exponent(double shine, double normal_spread) {
  if (!(normal_spread > 0)) return shine;
  const double limit = std::pow(1.18 / (2.0 * normal_spread), 2.0);
  return std::clamp(limit, 1.0, shine);
}

Vec3 shade_phong(const Scene& scene, const Material& m, const Vec3& albedo, const Vec3& point, const Vec3& normal,
                 const Vec3& view, double shine, const LightVisibility& vis) {
  Vec3 c;
  for (const Light& light : scene.lights) {
    const Vec3 to_light = light.position - point;
    const double dist = length(to_light);
    if (!(dist > 0)) continue;
    const Vec3 l = to_light / dist;
    const double ndotl = dot(normal, l);
    if (ndotl <= 0) continue;
    const double v = vis.visibility(light, point, normal);
    if (v <= 0) continue;
    Vec3 contrib = albedo * (m.kd * ndotl);
    if (m.ks > 0) {
      const Vec3 r = normal * (2.0 * ndotl) - l;  // mirror of l about the normal
      const double rdotv = dot(r, view);
      if (rdotv > 0) {
        const double s = m.ks * std::pow(rdotv, shine);
        contrib += Vec3{s, s, s};
      }
    }
    c += contrib * light.color * v;
  }
  return c;
}

}  // namespace ct
