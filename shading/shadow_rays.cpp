#include "shading/shadow_rays.h"

#include <algorithm>

namespace ct {

double point_rotation(const Vec3& p) {
  uint64_t h = 0x632BE59BD9B4E019ull;
  for (double c : {p.x, p.y, p.z}) {
    h ^= std::bit_cast<uint64_t>(c) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    h *= 0xFF51AFD7ED558CCDull;
    h ^= h >> 33;
  }
  return (h >> 11) * (1.0 / 9007199254740992.0) * 2.0 * M_PI;
}

Vec3 cap_sample(const Vec3& axis, double sin_a, int index, int total, double rotation) {
  // A multiplicative shuffle of the spiral's indices (a prime above any total, so a
  // permutation of [0, total)): neighbouring indices land far apart on the spiral.
  constexpr uint64_t kShuffle = 2654435761ull;
  const uint64_t k = (static_cast<uint64_t>(index) * kShuffle) % static_cast<uint64_t>(total);
  const double sin2 = sin_a * sin_a;
  const double versin_a = sin2 / (1.0 + std::sqrt(std::max(0.0, 1.0 - sin2)));  // 1 - cos a, stable
  const double vers = (k + 0.5) / total * versin_a;
  const double sin_t = std::sqrt(std::max(0.0, vers * (2.0 - vers)));
  const double phi = rotation + static_cast<double>(k) * (M_PI * (3.0 - std::sqrt(5.0)));
  const Frame f = Frame::from_w(axis);
  return normalize(f.to_world({sin_t * std::cos(phi), sin_t * std::sin(phi), 1.0 - vers}));
}

double ShadowRays::visibility(const Light& light, const LightSample& s) const {
  if (!enabled_ || !light.casts_shadows) return 1.0;
  if (s.inside) return 1.0;  // inside the emitter: nothing lies between
  const bool area = s.sin_a > 0;
  const int n = area ? samples_.count : 1;
  double through = 0;  // summed over the rays
  for (int j = 0; j < n; ++j) {
    const Vec3 dir = area ? cap_sample(s.dir, s.sin_a, samples_.first + j, samples_.total, samples_.rotation) : s.dir;
    double t_max = s.distance;
    if (area) {
      // Up to where the ray enters the light's sphere.
      const double b = s.distance * dot(dir, s.dir);
      const double r = light.radius;
      const double disc = r * r - (s.distance * s.distance - b * b);
      t_max = (b - std::sqrt(std::max(disc, 0.0))) * (1 - 1e-9);
    }
    const Ray ray{point_, dir, shadow_ray_offset(point_), t_max};
    ++counters_.shadow_rays;
    if (see_through_) {
      through += ray_transmittance(*see_through_, accel_, ray, self_, &counters_.ray_tests);
    } else if (!accel_.ray_occluded(ray, self_, &counters_.ray_tests)) {
      ++through;
    }
  }
  return through / n;
}

double ray_transmittance(const Scene& scene, const Accel& accel, Ray ray, uint32_t self, uint64_t* tests) {
  // Past this many transmissive occluders what is left is below a float's resolution
  // unless they all transmit nearly everything; a pathological stack ends the ray there.
  constexpr int kMaxOccluders = 256;
  double through = 1;
  for (int i = 0; i < kMaxOccluders && through > 0; ++i) {
    RayHit hit;
    if (!accel.ray_closest(ray, &hit, tests)) return through;
    double past = hit.t;
    if (hit.prim != self) {
      const Material& m = scene.materials[scene.material_of(hit.prim)];
      if (m.opaque()) return 0;
      through *= m.transmittance;
    }
    if (scene.kind(hit.prim) == PrimKind::sphere) {
      // On through its far side: the sphere counts once.
      const Sphere& s = scene.spheres[scene.local_index(hit.prim)];
      const Vec3 oc = ray.origin - s.center;
      const double b = dot(ray.dir, oc);
      const double disc = b * b - (length_squared(oc) - s.radius * s.radius);
      if (disc > 0) past = std::max(past, -b + std::sqrt(disc));
    }
    ray.t_min = past + shadow_ray_offset(ray.origin + ray.dir * past);
    if (!(ray.t_min < ray.t_max)) return through;
  }
  return through;
}

}  // namespace ct
