#include "core/geometry/surface_visibility.h"

#include <cmath>

#include "core/coverage/coverage.h"

namespace ct {

namespace {

// Whether sight lines from the apex may enter the solid through the end disk at `center`
// (radius rho) whose outward normal is `out`: the apex lies beyond the end's plane and the
// cone touches the disk's bounding sphere. Slack keeps the answer conservative when the
// apex lies in the plane to rounding.
bool may_look_in(const ConeFrame& cone, const Vec3& center, double rho, const Vec3& out, double scale) {
  if (rho <= 0) return false;  // the cylinder narrows to a point there: no opening
  if (dot(cone.apex - center, out) < -1e-9 * scale) return false;
  return inout_sphere(cone, center, rho * (1 + 1e-9));
}

}  // namespace

bool hidden_by_own_front(const Scene& scene, const ConeFrame& cone, uint32_t prim) {
  const Polygon* polygon = scene.as_polygon(prim);
  if (!polygon || polygon->surface == kNoSurface) return false;
  const Polygon& p = *polygon;
  const TessellatedSurface& s = scene.surfaces[p.surface];
  // A scale for the slack, without a square root: at least the distances involved.
  const Vec3 d = s.bound_center - cone.apex;
  const double scale = s.bound_radius + std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z);
  // Facing away from the apex by more than rounding (edge-on facets are evaluated).
  if (!(dot(p.normal, cone.apex - scene.vertices[p.first]) < -1e-9 * scale)) return false;
  if (!s.outward || !scene.materials[p.material].opaque()) return false;
  return !may_look_in(cone, s.base, s.base_rho, -s.axis, scale) &&
         !may_look_in(cone, s.top, s.top_rho, s.axis, scale);
}

}  // namespace ct
