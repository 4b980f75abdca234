// The solid a fat ray must pierce for a cone to touch a polygon: a convex prism that
// contains every point within `rho` of the polygon. Built from the polygon's convex hull in
// its own plane, each hull edge pushed out by rho (a corner that turns by more than 120
// degrees is cut by two tangent edges, so no corner sticks out further than 1.42 rho), and
// extruded by rho (plus the polygon's deviation from its plane) to both sides.
//
// Why a prism and not the polygon's box grown by rho: a long slanted facet (a tessellated
// cylinder's side, a mountain triangle) fills a small part of its box, and every facet of a
// thin cylinder has nearly the cylinder's box; measured on SPD, grown boxes hand 2.4-6.4
// candidates per touched primitive to the in/out test on the mesh scenes and rings.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/vec3.h"

namespace ct {

struct FatPrism {
  // Two rings of `ring` points each: the bottom cap, then the top cap, same order, convex.
  std::vector<Vec3> points;
  uint32_t ring = 0;
  // Half-spaces whose intersection is the prism: dot(normal, p) <= offset. The sides
  // first, face i between ring points i and i + 1, then the top cap, then the bottom cap
  // (quads_facing relies on this order).
  struct Face {
    Vec3 normal;
    double offset;
  };
  std::vector<Face> faces;

  // Quads of the closed surface (indices into points, four per quad; a quad whose last
  // two indices are equal is a triangle, as Embree reads it): both caps, then the sides.
  std::vector<uint32_t> quads() const;
  // The quads of the faces that `eye` sees, or nearly (within `slack` of their planes):
  // a ray from an eye outside the prism enters it through one of them.
  std::vector<uint32_t> quads_facing(const Vec3& eye, double slack) const;
  // True if p lies inside the prism or within `slack` of it.
  bool contains(const Vec3& p, double slack) const;
};

// The prism around the polygon `vertices` (unit plane normal `normal`, Newell's) grown by
// rho > 0. False if the polygon is degenerate (its hull in the plane has no area and no
// length): the caller falls back to a grown box.
bool make_fat_prism(std::span<const Vec3> vertices, const Vec3& normal, double rho, FatPrism* out);

// The same solid for a box, in the same layout (the fallback for degenerate polygons).
FatPrism make_box_prism(const Box3& box);

}  // namespace ct
