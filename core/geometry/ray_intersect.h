// Exact ray-primitive intersection: the ray mode's kernel (the baseline and reference for
// everything cones do) and hard shadow rays.
#pragma once

#include <cstdint>

#include "core/cone.h"
#include "core/scene.h"

namespace ct {

struct RayHit {
  double t = INFINITY;
  uint32_t prim = UINT32_MAX;
  Vec3 point;
  Vec3 normal;  // shading normal, facing the ray's origin
};

// Closest hit of `ray` with primitive `prim` in (ray.t_min, ray.t_max); fills `hit` and
// returns true only if it is closer than hit->t.
bool intersect_primitive(const Scene& scene, uint32_t prim, const Ray& ray, RayHit* hit);

// True if `prim` blocks the ray somewhere in (t_min, t_max). `self` is the primitive the
// ray leaves from: a planar primitive cannot block its own point; a sphere blocks it only
// where the ray passes through the sphere's interior. No planar primitive blocks a ray
// that starts in its own plane (a merged hit's point can lie on a coplanar neighbour).
bool occludes(const Scene& scene, uint32_t prim, const Ray& ray, uint32_t self);

// True if p lies in the plane of the planar primitive `prim` (to a relative 1e-9).
bool starts_in_plane_of(const Scene& scene, uint32_t prim, const Vec3& p);

// Shading normal of a polygon at a point of its plane (interpolated for NFF "pp"
// triangles and fans), not yet flipped toward a viewer.
Vec3 polygon_shading_normal(const Scene& scene, const Polygon& poly, const Vec3& p);

}  // namespace ct
