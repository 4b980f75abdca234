// Which polygons may merge into one hit: pieces of one flat surface (same material, same
// plane) are composited as one hit, so that a tessellated floor shows no cracks. The exact
// relation is coplanar_same_material; plane groups make it cheap to rule out. Every pair
// the relation accepts shares a group, so a polygon alone in its group (kNoPlaneGroup)
// merges with nothing and the hit list never compares it with the other hits. A group may
// also hold pairs the relation rejects (parallel planes at other offsets); the exact test
// still decides those. The second relation, same_surface, joins the facets of one
// tessellated cylinder or cone.
#pragma once

#include <cstdint>

#include "core/scene.h"

namespace ct {

// Same plane (normals parallel or antiparallel to 1e-9 in cosine, offsets equal to 1e-9 of
// the larger polygon's bounding radius) and same material. Polygons only.
bool coplanar_same_material(const Scene& scene, uint32_t a, uint32_t b);

// Sets Polygon::plane_group for every polygon (Scene::finalize calls it).
void assign_plane_groups(Scene& scene);

// The group of any primitive: kNoPlaneGroup for spheres, planes and solitary polygons.
inline uint32_t plane_group_of(const Scene& scene, uint32_t prim) {
  const Polygon* p = scene.as_polygon(prim);
  return p ? p->plane_group : kNoPlaneGroup;
}

// coplanar_same_material, with the group test first.
inline bool may_merge(const Scene& scene, uint32_t a, uint32_t b) {
  const uint32_t g = plane_group_of(scene, a);
  return g != kNoPlaneGroup && g == plane_group_of(scene, b) && coplanar_same_material(scene, a, b);
}

// The other merge: facets of one tessellated cylinder or cone are pieces of one object,
// as the paper counts objects, so the hit list may hold them as one hit (see
// build_hit_list). kNoSurface for spheres, planes and polygons of their own.
inline uint32_t surface_of(const Scene& scene, uint32_t prim) {
  const Polygon* p = scene.as_polygon(prim);
  return p ? p->surface : kNoSurface;
}

inline bool same_surface(const Scene& scene, uint32_t a, uint32_t b) {
  const uint32_t s = surface_of(scene, a);
  return s != kNoSurface && s == surface_of(scene, b);
}

}  // namespace ct
