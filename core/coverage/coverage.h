// Coverage kernels: which fraction of a cone a shape covers, as seen from the apex.
//
// The measure is solid angle: fraction = (solid angle of the shape's outline inside the
// cone's cap) / (solid angle of the cap), so spheres (caps), planes (hemispheres) and
// polygons (spherical polygons) are measured alike at every spread up to 1.5 rad.
// `exact` uses closed forms written to stay accurate at the extremes (spreads 1e-9..1.4 rad,
// distances 1e-4..1e7, grazing planes, tangent contact); `approx` uses the paper's planar
// polynomial approximations. Every result is finite and in [0, 1].
//
// Positions in the cone's cross-section are given in normalized tangent-plane coordinates
// of the cone frame: a direction (X, Y, Z) in frame coordinates maps to
// (X / Z, Y / Z) / tan_a, so the cone is the unit disk.
#pragma once

#include <cstdint>

#include "core/cone.h"
#include "core/enum_names.h"
#include "core/vec3.h"

namespace ct {

enum class CoverageMethod { exact, approx };
inline constexpr EnumName<CoverageMethod> kCoverageMethodNames[] = {
    {CoverageMethod::exact, "exact", "closed forms"}, {CoverageMethod::approx, "approx", "the paper's polynomials"}};
constexpr std::span<const EnumName<CoverageMethod>> enum_names(CoverageMethod) { return kCoverageMethodNames; }

// 64 sample directions over the cone's cap, one per cell of equal solid angle. Bit i of a
// mask is set when sample i lies inside the shape. Used to composite abutting surfaces
// without cracks (two triangles sharing an edge have disjoint masks).
using CoverageMask = uint64_t;
constexpr int kMaskSamples = 64;
constexpr CoverageMask kFullMask = ~CoverageMask(0);

// A position in the cone's cross-section, in normalized tangent-plane coordinates (the cone
// is the unit disk; see the top of this file).
struct TangentPoint {
  double x = 0, y = 0;
};

// Where mask sample i (0 <= i < kMaskSamples) lies for this cone: azimuth i * golden angle,
// polar angle theta_i with 1 - cos(theta_i) = ((i + 0.5) / 64) (1 - cos a), so each sample
// owns an equal solid angle. Spreads below 1e-4 rad use the planar positions
// r = sqrt((i + 0.5) / 64), which differ from the true ones by O(a^2) (< 1e-8 relative).
// These are exactly the positions the masks test.
TangentPoint coverage_mask_sample(const ConeFrame& cone, int i);

struct Coverage {
  double fraction = 0;    // in [0, 1]
  double cx = 0, cy = 0;  // centroid of the covered part (normalized tangent coordinates)
  CoverageMask mask = 0;  // filled when requested (see `want_mask`)
};

// Quick in/out tests: cheap and conservative; false only when the coverage is surely 0.
// The sphere test is the paper's: miss when SEP > T tan A + R / cos A.
bool inout_sphere(const ConeFrame& cone, const Vec3& center, double radius);
// Plane through `point` with unit `normal` (two-sided).
bool inout_plane(const ConeFrame& cone, const Vec3& point, const Vec3& normal);
// Polygon given by its bounding sphere and plane (two-sided).
bool inout_polygon(const ConeFrame& cone, const Vec3& bound_center, double bound_radius, const Vec3& plane_point,
                   const Vec3& plane_normal);

// Sphere seen from the apex; the apex inside the sphere gives fraction 1.
Coverage coverage_sphere(const ConeFrame& cone, const Vec3& center, double radius, CoverageMethod method,
                         bool want_mask = false);
// Infinite plane (two-sided): the directions from the apex that reach it.
Coverage coverage_plane(const ConeFrame& cone, const Vec3& point, const Vec3& normal, CoverageMethod method,
                        bool want_mask = false);
// Planar simple polygon (convex or not, either winding, two-sided), n >= 3 vertices.
// Parts behind the apex or nearer than cone.z_near are clipped away.
Coverage coverage_polygon(const ConeFrame& cone, const Vec3* vertices, int n, CoverageMethod method,
                          bool want_mask = false);

}  // namespace ct
