// An independent reference for the coverage kernels (tests only).
//
// The oracle shares no math with core/coverage/coverage_*.cpp: it integrates, in long double, over
// the azimuth phi around the cone's axis, the solid angle of the exactly computed set of
// directions inside the shape along the half-plane at phi. Directions are parametrized by
// s = tan(theta) (frame coordinates (s cos phi, s sin phi, 1)); the inside set in s is found
// from the shape's own equation (a quadratic for the sphere, a linear one for the plane,
// crossings of the polygon's boundary with the half-plane) and measured exactly by
// cos(theta_1) - cos(theta_2), written without cancellation. The phi integral is adaptive
// Gauss-Kronrod (7/15) with breakpoints where the integrand is known to be non-smooth.
//
// Also: direct 3D hit tests of one direction (for centroids, masks and Monte Carlo), and a
// stratified Monte Carlo estimate as a sanity check of the oracle itself.
#pragma once

#include <cstdint>
#include <functional>

#include "core/cone.h"
#include "core/coverage/coverage.h"
#include "core/vec3.h"

namespace ct::oracle {

using Real = long double;

struct Result {
  Real fraction = 0;
  Real error = 0;     // the integrator's estimate (sum of |K15 - G7| over the final intervals)
  int intervals = 0;  // adaptive intervals used
};

// tolerance: absolute, on the fraction.
Result sphere(const ConeFrame& cone, const Vec3& center, double radius, Real tolerance = 1e-13L);
Result plane(const ConeFrame& cone, const Vec3& point, const Vec3& normal, Real tolerance = 1e-13L);
Result polygon(const ConeFrame& cone, const Vec3* vertices, int n, Real tolerance = 1e-13L);

// Whether the direction through normalized tangent point (px, py) meets the shape (3D, long
// double). The polygon test applies the kernels' depth rule (z >= z_near, or z > 0).
bool sphere_hit(const ConeFrame& cone, const Vec3& center, double radius, Real px, Real py);
bool plane_hit(const ConeFrame& cone, const Vec3& point, const Vec3& normal, Real px, Real py);
bool polygon_hit(const ConeFrame& cone, const Vec3* vertices, int n, Real px, Real py);

// Stratified Monte Carlo over the cap (n x n strata of equal solid angle, one jittered
// direction each): the fraction of directions for which hit(px, py) holds.
double monte_carlo(const ConeFrame& cone, const std::function<bool(Real, Real)>& hit, int n, uint64_t seed);

// The planar reference for thin cones: area of the intersection of two disks (radii r1, r2,
// centre distance d, gap = d - r2 given separately for precision) over pi r1^2.
Real planar_lens_fraction(Real r1, Real r2, Real d, Real gap);

// Gauss-Kronrod rule self-check: integral over [-1, 1] of x^k by K15 and by G7.
void gauss_kronrod_monomial(int k, Real& kronrod, Real& gauss);

}  // namespace ct::oracle
