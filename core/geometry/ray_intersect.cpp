#include "core/geometry/ray_intersect.h"

#include <algorithm>
#include <cmath>

namespace ct {

namespace {

// Both roots of |o + t d - c|^2 = r^2 (d unit), computed without cancellation: the
// difference vector formulation keeps precision when the ray passes far from the centre.
bool sphere_roots(const Vec3& c, double r, const Ray& ray, double* t0, double* t1) {
  const Vec3 oc = ray.origin - c;
  const double b = dot(oc, ray.dir);
  const Vec3 perp = oc - ray.dir * b;  // centre-to-ray offset
  const double disc = r * r - length_squared(perp);
  if (disc < 0) return false;
  const double s = std::sqrt(disc);
  const double q = b >= 0 ? -(b + s) : -(b - s);  // stable quadratic root
  const double c0 = length_squared(oc) - r * r;
  double a0 = q, a1 = q != 0 ? c0 / q : 0;
  if (a0 > a1) std::swap(a0, a1);
  *t0 = a0;
  *t1 = a1;
  return true;
}

// Ray-space projection for Woop, Benthin and Wald's watertight test ("Watertight
// Ray/Triangle Intersection", JCGT 2013): edge functions depend only on the edge's two
// vertices, so triangles sharing an edge agree on which side every ray passes.
struct RaySpace {
  int kx, ky, kz;
  double sx, sy, sz;
  explicit RaySpace(const Vec3& d) {
    const double ax = std::fabs(d.x), ay = std::fabs(d.y), az = std::fabs(d.z);
    kz = (ax > ay) ? (ax > az ? 0 : 2) : (ay > az ? 1 : 2);
    kx = (kz + 1) % 3;
    ky = (kx + 1) % 3;
    if (d[kz] < 0) std::swap(kx, ky);
    sx = d[kx] / d[kz];
    sy = d[ky] / d[kz];
    sz = 1.0 / d[kz];
  }
  void project(const Vec3& p, const Vec3& o, double* x, double* y) const {
    const Vec3 a = p - o;
    *x = a[kx] - sx * a[kz];
    *y = a[ky] - sy * a[kz];
  }
};

// Winding number of the polygon around the ray (fan of triangles from vertex 0, each
// tested watertight). Non-zero means the ray passes inside, for convex and non-convex
// simple polygons alike.
int polygon_winding(const Vec3* v, uint32_t n, const Ray& ray) {
  const RaySpace rs(ray.dir);
  double x0, y0;
  rs.project(v[0], ray.origin, &x0, &y0);
  double xa, ya;
  rs.project(v[1], ray.origin, &xa, &ya);
  int winding = 0;
  for (uint32_t i = 1; i + 1 < n; ++i) {
    double xb, yb;
    rs.project(v[i + 1], ray.origin, &xb, &yb);
    // Edge functions of the fan triangle (v0, vi, vi+1) at the ray (the origin here).
    const double e0 = xa * yb - ya * xb;
    const double e1 = xb * y0 - yb * x0;
    const double e2 = x0 * ya - y0 * xa;
    // Woop's rule: a hit unless the signs are mixed; points on an edge count for both
    // triangles sharing it, so no ray slips through a shared edge.
    const bool has_neg = e0 < 0 || e1 < 0 || e2 < 0;
    const bool has_pos = e0 > 0 || e1 > 0 || e2 > 0;
    const double det = e0 + e1 + e2;
    if (!(has_neg && has_pos) && det != 0) winding += det > 0 ? 1 : -1;
    xa = xb;
    ya = yb;
  }
  return winding;
}

// Where the ray crosses the plane through p0 with normal n, if within (t_min, t_max).
bool plane_t(const Vec3& n, const Vec3& p0, const Ray& ray, double* t) {
  const double denom = dot(n, ray.dir);
  if (denom == 0) return false;
  *t = dot(n, p0 - ray.origin) / denom;
  return *t > ray.t_min && *t < ray.t_max;
}

bool polygon_t(const Scene& scene, const Polygon& poly, const Ray& ray, double* t) {
  const Vec3* v = scene.polygon_vertices(poly);
  return plane_t(poly.normal, v[0], ray, t) && polygon_winding(v, poly.count, ray) != 0;
}

// The visible root in (t_min, t_max). Outside visible: the first root in range; inside
// visible: only the far root. From inside a sphere either kind shows its inside (the far
// root).
bool sphere_t(const Sphere& s, const Ray& ray, double* t) {
  double t0, t1;
  if (!sphere_roots(s.center, s.radius, ray, &t0, &t1)) return false;
  if (!s.inside_visible && t0 > ray.t_min && t0 < ray.t_max) *t = t0;
  else if (t1 > ray.t_min && t1 < ray.t_max)
    *t = t1;
  else
    return false;
  return true;
}

// Whether p lies in the primitive's plane, to 1e-9 of its distance from the plane's point
// (plus a polygon's bounding radius).
bool in_plane(const Vec3& n, const Vec3& p0, double size, const Vec3& p) {
  const Vec3 d = p - p0;
  return std::fabs(dot(n, d)) <= 1e-9 * (size + length(d));
}
bool in_plane(const Scene& scene, const Polygon& poly, const Vec3& p) {
  return in_plane(poly.normal, scene.vertices[poly.first], poly.bound_radius, p);
}
bool in_plane(const Plane& pl, const Vec3& p) { return in_plane(pl.normal, pl.point, 0, p); }

}  // namespace

Vec3 polygon_shading_normal(const Scene& scene, const Polygon& poly, const Vec3& p) {
  if (!poly.has_vertex_normals) return poly.normal;
  const Vec3* v = scene.polygon_vertices(poly);
  const Vec3* nv = scene.normals.data() + poly.first;
  // Barycentric interpolation over the fan triangle whose projection holds p (the SPD
  // teapot's patches are triangles; larger patches use their fan).
  Vec3 best = poly.normal;
  for (uint32_t i = 1; i + 1 < poly.count; ++i) {
    const Vec3 e1 = v[i] - v[0], e2 = v[i + 1] - v[0], d = p - v[0];
    const Vec3 nn = cross(e1, e2);
    const double area2 = length_squared(nn);
    if (area2 == 0) continue;
    const double b1 = dot(cross(d, e2), nn) / area2;
    const double b2 = dot(cross(e1, d), nn) / area2;
    const double b0 = 1 - b1 - b2;
    const double tol = -1e-9;
    if (b0 >= tol && b1 >= tol && b2 >= tol) {
      const Vec3 n = nv[0] * b0 + nv[i] * b1 + nv[i + 1] * b2;
      const double len = length(n);
      return len > 0 ? n / len : poly.normal;
    }
    if (i == 1) {  // outside every triangle (representative points can be): clamp
      const Vec3 n = nv[0] * std::clamp(b0, 0.0, 1.0) + nv[1] * std::clamp(b1, 0.0, 1.0) +
                     nv[2] * std::clamp(b2, 0.0, 1.0);
      const double len = length(n);
      if (len > 0) best = n / len;
    }
  }
  return best;
}

bool intersect_primitive(const Scene& scene, uint32_t prim, const Ray& ray, RayHit* hit) {
  // Each family's t first; the shading data only for a hit closer than hit->t.
  auto closer = [&](double t) {
    if (!(t < hit->t)) return false;
    hit->t = t;
    hit->prim = prim;
    hit->point = ray.origin + ray.dir * t;
    return true;
  };
  return scene.visit(prim, Overloaded{[&](const Sphere& s) {
    double t;
    if (!sphere_t(s, ray, &t) || !closer(t)) return false;
    hit->normal = facing(normalize(hit->point - s.center), ray.dir);
    return true;
                                      },
                                      [&](const Polygon& p) {
    double t;
    if (!polygon_t(scene, p, ray, &t) || !closer(t)) return false;
    hit->normal = facing(polygon_shading_normal(scene, p, hit->point), ray.dir);
    return true;
  },
                     [&](const Plane& pl) {
    double t;
    if (!plane_t(pl.normal, pl.point, ray, &t) || !closer(t)) return false;
    hit->normal = facing(pl.normal, ray.dir);
    return true;
  }});
}

bool starts_in_plane_of(const Scene& scene, uint32_t prim, const Vec3& p) {
  return scene.visit(prim, Overloaded{[](const Sphere&) { return false; },
                                      [&](const Polygon& poly) { return in_plane(scene, poly, p); },
                                      [&](const Plane& pl) { return in_plane(pl, p); }});
}

bool occludes(const Scene& scene, uint32_t prim, const Ray& ray, uint32_t self) {
  // Any hit in range, without the shading data intersect_primitive builds.
  double t;
  return scene.visit(prim, Overloaded{[&](const Sphere& s) {
    if (prim != self) return sphere_t(s, ray, &t);
    // Leaving a sphere's surface: blocked by it only when heading into its interior,
    // and then up to the far side, which lies at t = -2 dot(o - c, d).
    const double far_t = -2.0 * dot(ray.origin - s.center, ray.dir);
    return far_t > 1e-9 * s.radius && far_t < ray.t_max;
                                      },
                                      [&](const Polygon& p) {
    return prim != self && !in_plane(scene, p, ray.origin) && polygon_t(scene, p, ray, &t);
  },
                     [&](const Plane& pl) {
    return prim != self && !in_plane(pl, ray.origin) && plane_t(pl.normal, pl.point, ray, &t);
  }});
}

}  // namespace ct
