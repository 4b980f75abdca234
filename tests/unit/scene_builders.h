// Small scenes built in code for the unit and render tests.
#pragma once

#include <cmath>
#include <vector>

#include "core/scene.h"

namespace ct::test {

// A camera at (0, 0, dist) looking down -z at the origin; pixel width `pixel` at unit
// distance (image_edges convention, square image of `res` pixels).
inline Scene empty_scene(int res, double dist = 10.0, double fov_deg = 30.0) {
  Scene s;
  s.path = "<test>";
  s.camera.from = {0, 0, dist};
  s.camera.at = {0, 0, 0};
  s.camera.up = {0, 1, 0};
  s.camera.fov_deg = fov_deg;
  s.camera.fov_convention = FovConvention::image_edges;
  s.camera.width = res;
  s.camera.height = res;
  s.background = {0.1, 0.2, 0.3};
  Material m;
  m.name = "white";
  m.color = {0.8, 0.8, 0.8};
  m.kd = 0.9;
  s.materials.push_back(m);
  Light l;
  l.position = {3, 4, 12};
  s.lights.push_back(l);
  return s;
}

inline void add_sphere(Scene& s, Vec3 c, double r, uint32_t material = 0) {
  Sphere sp;
  sp.center = c;
  sp.radius = r;
  sp.material = material;
  s.spheres.push_back(sp);
  s.sphere_locs.push_back({});
}

inline void add_polygon(Scene& s, const std::vector<Vec3>& v, uint32_t material = 0) {
  Polygon p;
  p.first = static_cast<uint32_t>(s.vertices.size());
  p.count = static_cast<uint32_t>(v.size());
  p.material = material;
  for (const Vec3& x : v) {
    s.vertices.push_back(x);
    s.normals.push_back({});
  }
  s.polygons.push_back(p);
  s.polygon_locs.push_back({});
}

inline void add_plane(Scene& s, Vec3 point, Vec3 normal, uint32_t material = 0) {
  Plane p;
  p.point = point;
  p.normal = normalize(normal);
  p.material = material;
  s.planes.push_back(p);
  s.plane_locs.push_back({});
}

// A grid of n x n quads over [-h, h]^2 at height z(x, y), each split into two triangles
// (abutting triangles everywhere, creases where z bends).
template <class Z>
void add_triangle_grid(Scene& s, int n, double h, Z z) {
  auto at = [&](int i, int j) {
    const double x = -h + 2 * h * i / n, y = -h + 2 * h * j / n;
    return Vec3{x, y, z(x, y)};
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      add_polygon(s, {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      add_polygon(s, {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
}

// A disk of radius r in the plane z = 0 as a fan of n triangles around its centre.
inline void add_disk_fan(Scene& s, double r, int n, Vec3 centre = {0, 0, 0}) {
  for (int k = 0; k < n; ++k) {
    const double a0 = 2 * M_PI * k / n, a1 = 2 * M_PI * (k + 1) / n;
    add_polygon(s, {centre, centre + Vec3{r * std::cos(a0), r * std::sin(a0), 0},
                    centre + Vec3{r * std::cos(a1), r * std::sin(a1), 0}});
  }
}

}  // namespace ct::test
