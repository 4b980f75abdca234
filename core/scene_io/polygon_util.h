// Polygon checks the loaders share: zero area (dropped with a warning), planarity (mesh
// faces with more than 3 vertices), and splitting a non-planar face into triangles.
#pragma once

#include <cstdint>
#include <vector>

#include "core/vec3.h"

namespace ct {

// Newell's area vector (twice the area times the unit normal), computed about the first
// vertex so that far-from-origin polygons keep their precision.
Vec3 polygon_area_vector(const Vec3* v, size_t n);

// True when the polygon has (numerically) zero area: |area vector| <= 1e-12 * extent^2,
// extent = the largest side of its bounding box. Collinear and repeated vertices count.
bool polygon_is_degenerate(const Vec3* v, size_t n);

// The largest distance of a vertex from the polygon's mean plane (Newell normal through
// the centroid), divided by the bounding-box diagonal.
double polygon_relative_nonplanarity(const Vec3* v, size_t n);

// Relative non-planarity (above) beyond which a polygon is split into triangles: NFF
// prints 6 digits.
constexpr double kPlanarTolerance = 1e-6;

// What becomes of a polygon before it enters the scene: the one rule for every format
// (NFF p and pp, JSON polygons, mesh faces). Zero-area ones are dropped; ones of more than
// 3 vertices that are non-planar beyond kPlanarTolerance are split into triangles
// (triangulate_mesh_face); each loader warns about both, naming where.
enum class PolygonFate { keep, drop_degenerate, split_nonplanar };
PolygonFate polygon_fate(const Vec3* v, size_t n);

// Triangulates a (possibly non-convex, non-planar) mesh face by ear
// clipping in its best-fit plane; falls back to a fan where no ear is found (self-
// intersecting outlines) or the polygon has more than 256 vertices (this ear clipping is
// O(n^3): hostile faces must not hang the loader).
// Returns index triples into v. `used_fallback` says whether the fan was needed.
std::vector<uint32_t> triangulate_mesh_face(const Vec3* v, size_t n, bool& used_fallback);

}  // namespace ct
