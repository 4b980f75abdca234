// Cylinder and cone tessellation into planar facets: see tessellate.h for the radius choice.
#include "core/scene_io/tessellate.h"

#include <cmath>
#include <numbers>

#include "core/scene_io/scene_ranges.h"

namespace ct {

std::string cone_problem(const ConeSpec& c) {
  if (!is_finite(c.base) || !is_finite(c.apex) || !std::isfinite(c.base_radius) || !std::isfinite(c.apex_radius))
    return "the cone has a non-finite coordinate or radius";
  if (!within_coordinate_range(c.base) || !within_coordinate_range(c.apex) ||
      !within_coordinate_range(c.base_radius) || !within_coordinate_range(c.apex_radius))
    return std::string("a coordinate or radius is out of range: ") + kCoordinateRangeReason;
  if (c.base.x == c.apex.x && c.base.y == c.apex.y && c.base.z == c.apex.z)
    return "base and apex coincide: the cone has no axis";
  if (c.base_radius == 0 && c.apex_radius == 0) return "both radii are zero";
  if ((c.base_radius > 0 && c.apex_radius < 0) || (c.base_radius < 0 && c.apex_radius > 0))
    return "the radii have opposite signs (negative radii, meaning inside visible, must both be "
           "negative)";
  const double axis = length(c.apex - c.base);
  const double scale = std::fmax(length(c.base), length(c.apex));
  if (!(axis > 1e-12 * scale)) return "base and apex are too close to define an axis";
  return {};
}

double facet_radius(double r, int segments) {
  const double n = segments;
  return r * std::numbers::pi / (n * std::sin(std::numbers::pi / n));
}

void append_tessellated_cone(Scene& scene, const ConeSpec& c, int segments, uint32_t material, const SourceLoc& loc) {
  const bool inside = c.base_radius < 0 || c.apex_radius < 0;
  const Vec3 axis = c.apex - c.base;
  const Frame frame = Frame::from_w(normalize(axis));
  const double rho0 = facet_radius(std::fabs(c.base_radius), segments);
  const double rho1 = facet_radius(std::fabs(c.apex_radius), segments);
  const bool base_point = rho0 == 0, apex_point = rho1 == 0;

  auto ring = [&](const Vec3& center, double rho, int i) {
    const double phi = 2 * std::numbers::pi * (i % segments) / segments;
    return center + frame.u * (rho * std::cos(phi)) + frame.v * (rho * std::sin(phi));
  };
  const bool with_normals = !scene.normals.empty();
  for (int i = 0; i < segments; ++i) {
    // (b_i, b_i+1, a_i+1, a_i) turns counterclockwise seen from outside: the edge along
    // increasing angle, then up the axis, has the outward normal tangent x axis.
    Vec3 quad[4];
    int n = 0;
    if (base_point) {
      quad[n++] = c.base;
    } else {
      quad[n++] = ring(c.base, rho0, i);
      quad[n++] = ring(c.base, rho0, i + 1);
    }
    if (apex_point) {
      quad[n++] = c.apex;
    } else {
      quad[n++] = ring(c.apex, rho1, i + 1);
      quad[n++] = ring(c.apex, rho1, i);
    }
    Polygon p;
    p.first = static_cast<uint32_t>(scene.vertices.size());
    p.count = static_cast<uint32_t>(n);
    p.material = material;
    p.surface = static_cast<uint32_t>(scene.surfaces.size());
    for (int k = 0; k < n; ++k) scene.vertices.push_back(inside ? quad[n - 1 - k] : quad[k]);
    if (with_normals) scene.normals.resize(scene.vertices.size());
    scene.polygons.push_back(p);
    scene.polygon_locs.push_back(loc);
  }
  TessellatedSurface surface;
  surface.base = c.base;
  surface.top = c.apex;
  surface.axis = frame.w;
  surface.base_rho = rho0;
  surface.top_rho = rho1;
  surface.outward = !inside;
  surface.base_radius = c.base_radius;
  surface.top_radius = c.apex_radius;
  surface.segments = segments;
  scene.surfaces.push_back(surface);
}

}  // namespace ct
