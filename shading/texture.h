// Textures: what a hit's diffuse albedo is. The checker lays squares in a flat primitive's
// plane along two axes chosen from its normal alone (so a plane and its reverse, or two
// polygons in one plane, share one board), with a corner at the world origin projected
// into the plane. Point-sampled at the point given (a hit's representative point).
#pragma once

#include <cstdint>

#include "core/scene.h"
#include "core/vec3.h"

namespace ct {

// Two orthonormal directions in the plane of unit normal `n`. Let k be the axis of n's
// largest |component| (x before y before z on ties) and i < j the other two: u is the
// unit projection of axis i into the plane, v that of axis j made perpendicular to u. For
// a normal along a coordinate axis, u and v are the other two axes exactly.
struct PlaneAxes {
  Vec3 u, v;
};
PlaneAxes checker_axes(const Vec3& n);

// colors[0] where floor(p.u / size) + floor(p.v / size) is even, colors[1] where odd.
Vec3 checker_color(const CheckerTexture& t, const Vec3& normal, const Vec3& point);

// The material's colour, or its checker's colour at `point` on primitive `prim` (a plane
// or polygon, in the plane of its geometric normal; the loaders give spheres no checker,
// and one built in code gets the material's colour).
Vec3 albedo(const Scene& scene, const Material& m, uint32_t prim, const Vec3& point);

}  // namespace ct
