#include "core/geometry/cone_hit.h"

#include <algorithm>
#include <cmath>

#include "core/geometry/ray_intersect.h"

namespace ct {

const char* cone_kind_name(ConeKind k) {
  switch (k) {
    case ConeKind::primary: return "primary";
    case ConeKind::shadow: return "shadow";
    case ConeKind::ambient: return "ambient";
    case ConeKind::reflection: return "reflection";
    case ConeKind::refraction: return "refraction";
    case ConeKind::block: return "block";
    case ConeKind::count: break;
  }
  return "?";
}

namespace {

// For a convex polygon, the directions from the apex that reach it form the polyhedral cone
// bounded by the planes through the apex and each edge. The cone misses the polygon when
// it lies wholly outside one of those planes: the angle between the axis and the plane's
// inward normal exceeds 90 degrees plus the spread, i.e. dot(n, w) < -sin(a) |n|. Cheap
// next to a coverage evaluation, and it rejects most of the candidates that the bounding
// sphere lets through near a triangle's corners and edges.
bool outside_an_edge_plane(const ConeFrame& cone, const Vec3* v, uint32_t count) {
  // The vertex mean lies inside a convex polygon (its bounding box centre may not).
  Vec3 mean;
  for (uint32_t i = 0; i < count; ++i) mean += v[i];
  const Vec3 inside = mean / count - cone.apex;
  // Slack against rounding: never reject a cone that touches.
  const double sin_a = cone.sin_a + 1e-12;
  Vec3 a = v[count - 1] - cone.apex;
  for (uint32_t i = 0; i < count; ++i) {
    const Vec3 b = v[i] - cone.apex;
    Vec3 n = cross(a, b);
    a = b;
    const double side = dot(n, inside);
    if (side == 0) continue;
    if (side < 0) n = -n;
    // dot(n, w) < -sin_a |n|, squared (no square root): both sides negative.
    const double d = dot(n, cone.frame.w);
    if (d < 0 && d * d > sin_a * sin_a * length_squared(n)) return true;
  }
  return false;
}

// A convex polygon that crosses the cone's far depth (a neighbouring facet of the surface a
// shadow cone leaves, mostly: the cone ends a clearance above it) counts only if some of
// what the cone covers lies nearer than z_far, since its representative point lies in the
// covered part (convex: the part of a convex polygon in a cone) and a point beyond z_far is
// no hit. So its part nearer than z_far, clipped off (with slack against rounding), that lies
// wholly outside an edge plane of the cone, rules it out before its coverage is computed.
// Measured on the diffuse SPD teapot at 512x512, 113,461 of the shadow cones' 308,458
// coverage evaluations were such polygons.
constexpr uint32_t kMaxClippedVertices = 16;

bool covers_only_beyond_far_end(const Scene& scene, const ConeFrame& cone, const Polygon& p) {
  if (!std::isfinite(cone.z_far) || p.count + 1 > kMaxClippedVertices) return false;
  const Vec3* v = scene.polygon_vertices(p);
  double depth[kMaxClippedVertices];
  double deepest = -INFINITY;
  const double far = cone.z_far +
                     1e-9 * (std::fabs(cone.z_far) + length(p.bound_center - cone.apex) + p.bound_radius);
  for (uint32_t i = 0; i < p.count; ++i) {
    depth[i] = dot(v[i] - cone.apex, cone.frame.w);
    deepest = std::fmax(deepest, depth[i]);
  }
  if (!(deepest > far)) return false;  // wholly nearer: nothing to clip
  Vec3 clipped[kMaxClippedVertices];
  uint32_t n = 0;
  for (uint32_t i = 0; i < p.count; ++i) {
    const uint32_t j = (i + 1) % p.count;
    const bool in_i = depth[i] <= far, in_j = depth[j] <= far;
    if (in_i) clipped[n++] = v[i];
    if (in_i != in_j) clipped[n++] = v[i] + (v[j] - v[i]) * ((far - depth[i]) / (depth[j] - depth[i]));
  }
  if (n < 3) return n == 0;  // a vertex or an edge at the far depth: left to the kernel
  return outside_an_edge_plane(cone, clipped, n);
}

}  // namespace

bool cone_may_touch(const Scene& scene, const ConeFrame& cone, uint32_t prim) {
  return scene.visit(prim, Overloaded{[&](const Sphere& s) { return inout_sphere(cone, s.center, s.radius); },
                                      [&](const Polygon& p) {
    return inout_polygon(cone, p.bound_center, p.bound_radius, scene.vertices[p.first], p.normal) &&
           !(p.convex && outside_an_edge_plane(cone, scene.polygon_vertices(p), p.count)) &&
           !(p.convex && covers_only_beyond_far_end(scene, cone, p));
                                      },
                                      [&](const Plane& p) { return inout_plane(cone, p.point, p.normal); }});
}

double near_depth(const Scene& scene, uint32_t prim, const Vec3& apex) {
  return scene.visit(prim,
                     Overloaded{[&](const Sphere& s) { return std::max(0.0, length(s.center - apex) - s.radius); },
                                [&](const Polygon& p) {
    // The larger of two lower bounds: the bounding sphere's, and the distance to the
    // polygon's plane (tight for big walls and floors).
    const double plane = std::fabs(dot(p.normal, apex - scene.vertices[p.first]));
    return std::max({0.0, length(p.bound_center - apex) - p.bound_radius, plane});
                                },
                                [&](const Plane& p) { return std::fabs(dot(p.normal, apex - p.point)); }});
}

double far_visible_depth(const Scene& scene, uint32_t prim, const Vec3& apex) {
  return scene.visit(prim,
                     Overloaded{[&](const Sphere& s) {
    const double d = length(s.center - apex);
    // Seen from outside, the visible cap ends at the silhouette, sqrt(d^2 - R^2) away.
    if (s.inside_visible || d <= s.radius) return d + s.radius;
    return std::sqrt((d - s.radius) * (d + s.radius));
                                },
                                [&](const Polygon& p) { return length(p.bound_center - apex) + p.bound_radius; },
                                [](const Plane&) { return static_cast<double>(INFINITY); }});
}

namespace {

Vec3 centroid_direction(const ConeFrame& cone, const Coverage& c) {
  const Vec3 local{c.cx * cone.tan_a, c.cy * cone.tan_a, 1.0};
  return normalize(cone.frame.to_world(local));
}

// Where the ray from the apex along `dir` meets the plane through p0 with normal n, with
// its depth and side; the caller sets the normal.
bool point_on_plane(const ConeFrame& cone, const Vec3& dir, const Vec3& n, const Vec3& p0, ConeHit* hit) {
  const double denom = dot(n, dir);
  if (denom == 0) return false;
  const double t = dot(n, p0 - cone.apex) / denom;
  if (!(t > 0)) return false;
  hit->point = cone.apex + dir * t;
  hit->faces_apex = denom < 0;
  hit->depth = t;
  return true;
}

// The representative point: where the ray from the apex through the covered part's
// centroid meets the primitive. For a sphere the centroid ray can graze past the outline
// (the centroid is a planar estimate), so fall back to the point of the outline nearest
// to that ray, never a horizon point. For a polygon or a plane it is where the ray meets
// the plane: intersect_primitive would compute the same point and normal, after a
// point-in-polygon test whose answer changes nothing here. The centroid ray may miss a
// non-convex polygon itself but still meets its plane, which is where the covered part
// lies.
bool representative_point(const Scene& scene, const ConeFrame& cone, uint32_t prim, const Vec3& dir, ConeHit* hit) {
  return scene.visit(prim, Overloaded{[&](const Sphere& s) {
    Ray ray{cone.apex, dir, 0.0, INFINITY};
    RayHit rh;
    if (intersect_primitive(scene, prim, ray, &rh)) {
      hit->point = rh.point;
      hit->normal = rh.normal;
      hit->depth = rh.t;
      return true;
    }
    const Vec3 oc = s.center - cone.apex;
    const double t = std::max(dot(oc, dir), 0.0);
    const Vec3 off = cone.apex + dir * t - s.center;
    const double len = length(off);
    const Vec3 n = len > 0 ? off / len : -dir;
    hit->point = s.center + n * s.radius;
    hit->normal = facing(n, dir);
    hit->depth = length(hit->point - cone.apex);
    return true;
                                      },
                                      [&](const Polygon& p) {
    if (!point_on_plane(cone, dir, p.normal, scene.vertices[p.first], hit)) return false;
    hit->normal = facing(polygon_shading_normal(scene, p, hit->point), dir);
    return true;
  },
                     [&](const Plane& p) {
    if (!point_on_plane(cone, dir, p.normal, p.point, hit)) return false;
    hit->normal = facing(p.normal, dir);
    return true;
  }});
}

}  // namespace

bool cone_coverage(const Scene& scene, const ConeFrame& cone, uint32_t prim, CoverageMethod method, ConeHit* hit,
                   ConeCounters& counters) {
  ++counters.coverage_evals;
  const Coverage c = scene.visit(
      prim, Overloaded{[&](const Sphere& s) { return coverage_sphere(cone, s.center, s.radius, method, true); },
                       [&](const Polygon& p) {
    return coverage_polygon(cone, scene.polygon_vertices(p), static_cast<int>(p.count), method, true);
                       },
                       [&](const Plane& p) { return coverage_plane(cone, p.point, p.normal, method, true); }});
  // Below 1e-12 of the cone a "hit" is rounding noise of the kernels (a polygon edge-on
  // outside the cone sums its sectors to ~1e-17, not to 0) and invisible in a float image.
  if (!(c.fraction > kMinHitCoverage)) return false;
  if (!representative_point(scene, cone, prim, centroid_direction(cone, c), hit)) return false;
  // Depth range: measured along the axis from the apex, as z_near / z_far are. The polygon
  // kernel clips at z_near, so a polygon's covered part lies beyond it; the sphere and plane
  // kernels do not clip, and a sphere that reaches past z_near occludes there even where
  // the point it is represented by lies nearer (a ball resting on the floor, seen by the
  // shadow cones of the floor around its contact, which start a clearance above the floor):
  // it is kept, with its point where it is (a point of the sphere just short of z_near).
  const double z = dot(hit->point - cone.apex, cone.frame.w);
  if (z > cone.z_far) return false;
  if (z < cone.z_near &&
      (scene.kind(prim) != PrimKind::sphere || !(far_visible_depth(scene, prim, cone.apex) > cone.z_near)))
    return false;
  hit->prim = prim;
  hit->coverage = std::min(c.fraction, 1.0);
  hit->mask = c.fraction >= 1.0 ? kFullMask : c.mask;
  hit->footprint = hit->depth * cone.tan_a;
  ++counters.hits;
  return true;
}

}  // namespace ct
