// Ambient light, as the paper suggests: the sky (Scene::ambient, a radiance the same from
// every direction) reaches a point through what surrounds it, estimated by a few very
// broad cones (shading/ambient_cones.h) or, in ray mode, by cosine-weighted rays. What is
// reflected is Lambertian: kd x albedo x the cosine-weighted mean radiance arriving, which
// is kd x albedo x the ambient colour where nothing occludes.
//
// To stop the regress, what an occluder sends back is a simple model, not traced again:
// the ambient colour times half its own kd x albedo (an occluder facing the point sees
// about half the sky: the point's surface and what stands on it fill the rest), plus its
// emission. Occluders farther than the ambient distance do not count: the sky's radiance
// stands for everything beyond. A spherical light's emitter is sky too: its light is the
// light's own (shade_phong), which ambient must not count twice.
#pragma once

#include <vector>

#include "accel/accel.h"
#include "core/scene.h"
#include "core/vec3.h"
#include "shading/render_counters.h"
#include "shading/render_options.h"

namespace ct {

// The distance within which occluders hide the sky: o.ambient_distance, or where it is 0,
// half the diagonal of the finite primitives' bounds, the lights' emitters left out (1 if
// there are none).
double ambient_distance(const Scene& scene, const RenderOptions& o);

// Whether the render traces ambient light at all: off, or a black ambient colour, trace
// nothing.
inline bool ambient_enabled(const Scene& scene, const RenderOptions& o) {
  return o.ambient != AmbientMethod::off && (scene.ambient.x > 0 || scene.ambient.y > 0 || scene.ambient.z > 0);
}

// Whether `prim` is a spherical light's emitter (Scene::add_light_emitters).
bool is_light_emitter(const Scene& scene, uint32_t prim);

// The radiance an occluder sends back toward the point (see above), from its material at
// `point`.
Vec3 occluder_radiance(const Scene& scene, uint32_t prim, const Vec3& point);

// Unit direction of ambient sample `index` of `total` over the hemisphere around `normal`,
// cosine-weighted (sin^2 of the polar angle uniform), stratified: a sunflower spiral whose
// indices are shuffled, turned by `rotation` radians.
Vec3 hemisphere_sample(const Vec3& normal, int index, int total, double rotation);

// Ray mode's ambient: the mean radiance arriving over rays [first, first + count) of
// `total` (hemisphere_sample), each the sky's within `distance` or its first occluder's
// (opaque as its transmittance says). The cosine-weighted mean, without kd x albedo.
struct AmbientSamples {
  int first = 0, count = 1, total = 1;
  double rotation = 0;
};
Vec3 ambient_by_rays(const Scene& scene, const Accel& accel, const Vec3& point, const Vec3& normal, double distance,
                     const AmbientSamples& samples, RenderCounters& counters);

// What a point reflects of the ambient light given the mean radiance arriving (the
// constant method: the ambient colour itself).
inline Vec3 ambient_reflected(const Material& m, const Vec3& albedo, const Vec3& arriving) {
  return albedo * arriving * m.kd;
}

}  // namespace ct
