// What a surface does to a cone that it reflects or refracts (the paper's figure 3): the
// axis turns as a ray's does, and the spread and virtual origin follow from the surface's
// curvature over the footprint, through the general (not only paraxial) mirror and lens
// equations.
//
// A beam here is the cone where it meets the surface: its axis, its radius `width` there
// and `rate`, the signed tan of its half angle (the radius grows by `rate` per unit of
// distance; negative while it converges). Its vergence rate / width is the inverse of the
// distance to its apex: behind the surface when it diverges, ahead (a focus) when it
// converges. Width and rate, unlike spread and apex, pass through a focus and through a
// parallel beam without a pole.
//
// At incidence angle i on a surface of curvature k (1 / radius; positive where the surface
// bulges toward the incoming beam, as a sphere seen from outside), Coddington's equations
// give two foci, tangential (in the plane of incidence) and sagittal (across it). With V the
// incoming vergence, n and n' the indices on either side and r the refraction angle:
//
//   reflection   V_t = V + 2k / cos i              V_s = V + 2k cos i
//   refraction   n' cos^2 r V_t = n cos^2 i V - (n' cos r - n cos i) k
//                n' V_s         = n V         - (n' cos r - n cos i) k
//
// and the beam's width in the plane of incidence changes by cos r / cos i (1 for a mirror).
// A cone stays circular: it takes the geometric mean of the two widths (the beam's
// cross-section area) and the mean of the two rates (over the rim, the radial rate of a
// beam whose rates are t and s in two perpendicular planes averages (t + s) / 2). At
// normal incidence both foci agree, and these are the paraxial mirror and lens equations.
#pragma once

#include <optional>

#include "core/cone.h"
#include "core/vec3.h"

namespace ct {

struct Beam {
  Vec3 point;  // on the surface
  Vec3 dir;    // unit
  double width = 0;
  double rate = 0;  // signed tan of the half angle
};

// Half angles past this (80 degrees) are taken as this: the coverage kernels need a half
// angle below pi/2, and a beam spread wider sees the whole hemisphere anyway.
constexpr double kMaxBeamRate = 5.671281819617709;  // tan(80 degrees)

// The beam of `c` where its axis reaches distance t along it.
Beam beam_at(const Cone& c, double t);

// The mirror of `dir` about `normal` (unit, either side).
Vec3 reflect_dir(const Vec3& dir, const Vec3& normal);

// The beam `in` reflected at a surface of unit normal `normal` (either side) and curvature
// `curvature` (see above), its half angle then grown by `extra_spread` radians (a dull
// reflection: in quadrature where the beam diverges, spread_rate in the .cpp) and kept
// within kMaxBeamRate.
Beam reflect_beam(const Beam& in, const Vec3& normal, double curvature, double extra_spread = 0);

// The beam `in` refracted from index `n_in` into `n_out` (see above; `extra_spread` for
// translucency); none past the critical angle (total internal reflection).
std::optional<Beam> refract_beam(const Beam& in, const Vec3& normal, double curvature, double n_in, double n_out,
                                 double extra_spread = 0);

// The fraction of unpolarized light reflected at a dielectric interface: Fresnel's
// equations, exact; 1 past the critical angle. `cos_in` is |cos| of the incidence angle.
double fresnel_dielectric(double cos_in, double n_in, double n_out);

// The cones a beam fills over distances [0, length] from its surface point, for the
// coverage kernels, which need an apex behind what they test:
//   diverging    one cone, its apex width / rate behind the point;
//   parallel     (|rate| below width / max_apex) as diverging with that least rate, its
//                apex max_apex behind;
//   converging   up to the focus (width / -rate ahead), a cone whose apex is the focus and
//                whose axis points back at the surface (`reversed`: its hits come in the
//                beam's order farthest depth first); past the focus, a cone from the focus
//                onward, whose sight lines come through the focus turned half a turn about
//                the axis.
struct BeamCone {
  Cone cone;
  bool reversed = false;
};
struct BeamCones {
  BeamCone part[2];
  int count = 0;
};
BeamCones beam_cones(const Beam& b, double length, double max_apex);

}  // namespace ct
