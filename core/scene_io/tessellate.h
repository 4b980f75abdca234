// Cylinders and cones (NFF "c", JSON "cylinder"/"cone") become planar facets: conetrace has
// no curved-side primitive. No end caps, as in NFF.
#pragma once

#include <string>

#include "core/scene.h"

namespace ct {

struct ConeSpec {
  Vec3 base;
  double base_radius = 0;  // NFF: negative radii mean only the inside is visible
  Vec3 apex;
  double apex_radius = 0;
};

// Why the cone cannot be tessellated ("" if it can): non-finite values, base and apex
// coincident, both radii zero, radii of opposite signs.
std::string cone_problem(const ConeSpec& cone);

// The radius at which the N facet edges are placed for a true radius r (r > 0):
//   rho = r * pi / (N sin(pi / N)).
// Why: the silhouette width of a convex prism seen from a direction perpendicular to its
// axis, averaged over directions, is its perimeter / pi (Cauchy's formula). The N-gon of
// circumradius rho has perimeter 2 N rho sin(pi/N); setting perimeter / pi = 2r makes the
// mean silhouette width of the facets equal to the true diameter. Counts of rays (or cone
// coverage) hitting a tessellated cylinder are then unbiased against the true cylinder,
// which matters when comparing per-scene hit counts with published figures. (Inscribed
// vertices, rho = r, would undercount by up to 1 - sin(pi/N) N / pi: 0.6% at N = 16.)
double facet_radius(double r, int segments);

// Appends `segments` facets around the axis (quads, or triangles where a radius is 0) to
// the scene's polygons, each with `loc`, and one TessellatedSurface to scene.surfaces.
// Faces point outward (counterclockwise seen from outside) unless the radii are negative,
// then inward. Requires cone_problem(cone) == "" and segments >= 3.
void append_tessellated_cone(Scene& scene, const ConeSpec& cone, int segments, uint32_t material,
                             const SourceLoc& loc);

}  // namespace ct
