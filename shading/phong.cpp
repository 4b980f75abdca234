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
  // A surface that reflects nothing (an emitter, black) needs no shadows.
  const bool diffuse = m.kd > 0 && (albedo.x > 0 || albedo.y > 0 || albedo.z > 0);
  if (!diffuse && !(m.ks > 0)) return c;
  for (const Light& light : scene.lights) {
    const LightSample ls = sample_light(light, point);
    if (!(ls.distance > 0)) continue;
    const double f = cosine_factor(ls, normal);
    if (f <= 0) {
      vis.faces_away(light);
      continue;
    }
    const double v = vis.visibility(light, ls);
    if (v <= 0) continue;
    Vec3 contrib = albedo * (m.kd * f);
    const double ndotl = dot(normal, ls.dir);
    if (m.ks > 0 && ndotl > 0) {
      const Vec3 r = normal * (2.0 * ndotl) - ls.dir;  // mirror of the light's direction about the normal
      const double rdotv = dot(r, view);
      if (rdotv > 0) {
        const double s = m.ks * std::pow(rdotv, shine);
        contrib += Vec3{s, s, s};
      }
    }
    c += contrib * ls.peak * v;
  }
  return c;
}

}  // namespace ct
