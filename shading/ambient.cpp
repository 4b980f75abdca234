#include "shading/ambient.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "shading/shadow_rays.h"
#include "shading/texture.h"

namespace ct {

namespace {
// The fraction of its own kd x albedo x the ambient colour an occluder sends back (see
// ambient.h).
constexpr double kOccluderSky = 0.5;
}  // namespace

double ambient_distance(const Scene& scene, const RenderOptions& o) {
  if (o.ambient_distance > 0) return o.ambient_distance;
  Box3 b;
  for (uint32_t p = 0; p < scene.first_plane(); ++p)
    if (!is_light_emitter(scene, p)) b.extend(scene.prim_bounds(p));
  return b.empty() ? 1.0 : std::max(1e-9, 0.5 * length(b.extent()));
}

bool is_light_emitter(const Scene& scene, uint32_t prim) {
  for (const Light& l : scene.lights)
    if (l.emitter == prim) return true;
  return false;
}

Vec3 occluder_radiance(const Scene& scene, uint32_t prim, const Vec3& point) {
  const Material& m = scene.materials[scene.material_of(prim)];
  return m.emission + albedo(scene, m, prim, point) * scene.ambient * (kOccluderSky * m.kd);
}

Vec3 hemisphere_sample(const Vec3& normal, int index, int total, double rotation) {
  // The multiplicative shuffle of cap_sample (shadow_rays.cpp): neighbouring indices land
  // far apart on the spiral.
  constexpr uint64_t kShuffle = 2654435761ull;
  const uint64_t k = (static_cast<uint64_t>(index) * kShuffle) % static_cast<uint64_t>(total);
  const double sin2 = (k + 0.5) / total;  // cosine-weighted: sin^2 of the polar angle uniform
  const double sin_t = std::sqrt(sin2), cos_t = std::sqrt(1.0 - sin2);
  const double phi = rotation + static_cast<double>(k) * (M_PI * (3.0 - std::sqrt(5.0)));
  const Frame f = Frame::from_w(normal);
  return normalize(f.to_world({sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t}));
}

Vec3 ambient_by_rays(const Scene& scene, const Accel& accel, const Vec3& point, const Vec3& normal, double distance,
                     const AmbientSamples& samples, RenderCounters& counters) {
  Vec3 sum;
  for (int j = 0; j < samples.count; ++j) {
    const Vec3 dir = hemisphere_sample(normal, samples.first + j, samples.total, samples.rotation);
    const Ray ray{point, dir, shadow_ray_offset(point), distance};
    RayHit hit;
    ++counters.ambient_rays;
    if (!accel.ray_closest(ray, &hit, &counters.ray_tests) || is_light_emitter(scene, hit.prim)) {
      sum += scene.ambient;
      continue;
    }
    const double t = scene.materials[scene.material_of(hit.prim)].transmittance;
    sum += scene.ambient * t + occluder_radiance(scene, hit.prim, hit.point) * (1.0 - t);
  }
  return sum / std::max(1, samples.count);
}

}  // namespace ct
