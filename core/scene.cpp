#include "core/scene.h"

#include <cmath>

#include "core/plane_groups.h"

namespace ct {

template <class T>
static uint64_t held(const std::vector<T>& v) {
  return static_cast<uint64_t>(v.capacity()) * sizeof(T);
}

uint64_t Scene::memory_bytes() const {
  return held(materials) + held(lights) + held(spheres) + held(polygons) + held(planes) + held(vertices) +
         held(normals) + held(sphere_locs) + held(polygon_locs) + held(plane_locs) + held(surfaces);
}

const SourceLoc& Scene::loc_of(uint32_t prim) const {
  static const SourceLoc unknown;
  const std::vector<SourceLoc>* family_locs[] = {&sphere_locs, &polygon_locs, &plane_locs};
  const std::vector<SourceLoc>& locs = *family_locs[static_cast<int>(kind(prim))];
  const uint32_t i = local_index(prim);
  return i < locs.size() ? locs[i] : unknown;
}

// Newell's method: robust for non-convex polygons and for nearly collinear leading
// vertices, unlike the cross product of the first two edges.
static Vec3 newell_normal(const Vec3* v, uint32_t n) {
  Vec3 s;
  for (uint32_t i = 0; i < n; ++i) {
    const Vec3& a = v[i];
    const Vec3& b = v[(i + 1) % n];
    s.x += (a.y - b.y) * (a.z + b.z);
    s.y += (a.z - b.z) * (a.x + b.x);
    s.z += (a.x - b.x) * (a.y + b.y);
  }
  return s;
}

void Scene::finalize() {
  std::vector<Vec3> local;
  for (Polygon& p : polygons) {
    const Vec3* v = polygon_vertices(p);
    // Newell's sums are translation-sensitive in floating point: centre them first.
    Box3 box;
    for (uint32_t i = 0; i < p.count; ++i) box.extend(v[i]);
    const Vec3 c = box.center();
    local.resize(p.count);
    for (uint32_t i = 0; i < p.count; ++i) local[i] = v[i] - c;
    const Vec3 n = newell_normal(local.data(), p.count);
    const double len = length(n);
    p.normal = len > 0 ? n / len : Vec3{0, 0, 1};  // degenerate: coverage comes out 0
    p.bound_center = c;
    // The edge-plane in/out test needs the polygon's projection to be convex: planar to
    // the loaders' tolerance (NFF prints 6 digits) and convex in its plane.
    double extent = 0;
    for (uint32_t i = 0; i < p.count; ++i) extent = std::fmax(extent, length(local[i]));
    p.convex = len > 0;
    for (uint32_t i = 1; i < p.count && p.convex; ++i)
      p.convex = std::fabs(dot(local[i] - local[0], p.normal)) <= 1e-6 * extent;
    for (uint32_t i = 0; i < p.count && p.convex; ++i) {
      const Vec3 e0 = local[(i + 1) % p.count] - local[i], e1 = local[(i + 2) % p.count] - local[(i + 1) % p.count];
      p.convex = dot(cross(e0, e1), n) >= 0;
    }
    double r2 = 0;
    for (uint32_t i = 0; i < p.count; ++i) r2 = std::fmax(r2, length_squared(v[i] - c));
    p.bound_radius = std::sqrt(r2);
  }
  assign_plane_groups(*this);
  // TessellatedSurface bounds: the box of the member facets' bounding spheres, then the sphere around
  // that box (a facet's bounding sphere lies inside it).
  std::vector<Box3> boxes(surfaces.size());
  for (const Polygon& p : polygons) {
    if (p.surface == kNoSurface) continue;
    const Vec3 r{p.bound_radius, p.bound_radius, p.bound_radius};
    boxes.at(p.surface).extend(p.bound_center - r);
    boxes[p.surface].extend(p.bound_center + r);
  }
  for (size_t i = 0; i < boxes.size(); ++i) {
    if (boxes[i].empty()) continue;
    surfaces[i].bound_center = boxes[i].center();
    surfaces[i].bound_radius = 0.5 * length(boxes[i].hi - boxes[i].lo);
  }
}

Box3 Scene::prim_bounds(uint32_t prim) const {
  return visit(prim, Overloaded{[](const Sphere& s) {
    // Both corners extended: an inside-visible sphere (NFF) has a negative radius.
    const Vec3 r{s.radius, s.radius, s.radius};
    Box3 b;
    b.extend(s.center - r);
    b.extend(s.center + r);
    return b;
                                },
                                [&](const Polygon& p) {
    Box3 b;
    for (uint32_t i = 0; i < p.count; ++i) b.extend(vertices[p.first + i]);
    return b;
  },
               [](const Plane&) {
    return Box3{{-INFINITY, -INFINITY, -INFINITY}, {INFINITY, INFINITY, INFINITY}};
  }});
}

Box3 Scene::finite_bounds() const {
  Box3 b;
  for (uint32_t p = 0; p < first_plane(); ++p) b.extend(prim_bounds(p));
  return b;
}

void Scene::add_light_emitters() {
  for (size_t i = 0; i < lights.size(); ++i) {
    Light& l = lights[i];
    if (l.type != LightType::sphere || !l.visible || l.emitter != UINT32_MAX) continue;
    Material m;
    m.name = "<light " + std::to_string(i) + ">";
    m.color = {0, 0, 0};
    m.kd = 0;
    m.emission = l.color;
    m.loc = l.loc;
    materials.push_back(m);
    Sphere s;
    s.center = l.position;
    s.radius = l.radius;
    s.material = static_cast<uint32_t>(materials.size() - 1);
    l.emitter = static_cast<uint32_t>(spheres.size());
    spheres.push_back(s);
    sphere_locs.push_back(l.loc);
  }
}

}  // namespace ct
