// Cone: a ray extended by a spread angle and a virtual origin (Amanatides 1984).
// The apex lies `virtual_offset` behind `origin` along the axis; the radius at distance t
// from the origin along the axis is (t + virtual_offset) * tan_spread. The spread is the
// half angle, axis to boundary, as in the paper.
#pragma once

#include <cmath>

#include "core/vec3.h"

namespace ct {

struct Ray {
  Vec3 origin;
  Vec3 dir;  // unit
  double t_min = 0;
  double t_max = INFINITY;
};

struct Cone {
  Vec3 origin;
  Vec3 dir;                   // unit axis
  double tan_spread = 0;      // tan of the half angle; 0 is a ray
  double virtual_offset = 0;  // apex = origin - dir * virtual_offset
  double t_min = 0;           // useful range along the axis, measured from origin
  double t_max = INFINITY;

  Vec3 apex() const { return origin - dir * virtual_offset; }
  double radius_at(double t) const { return (t + virtual_offset) * tan_spread; }
  Ray axis_ray() const { return {origin, dir, t_min, t_max}; }
};

// What every coverage kernel needs about one cone, computed once per cone so that the
// per-primitive tests cost a few multiplications (the paper precomputes tan A, 1/cos A).
// All angular quantities refer to the apex. `z_near`/`z_far` bound the useful depth
// measured along the axis from the apex.
struct ConeFrame {
  Vec3 apex;
  Frame frame;          // frame.w is the axis
  double half_angle;    // a, in [0, pi/2)
  double tan_a, sin_a, cos_a, inv_cos_a;
  double versin_a;      // 1 - cos a, as 2 sin^2(a/2): exact for tiny a
  double cap_area;      // solid angle of the cone, 2 pi (1 - cos a)
  double z_near, z_far;

  static ConeFrame from(const Cone& c) {
    ConeFrame f;
    f.apex = c.apex();
    f.frame = Frame::from_w(c.dir);
    f.half_angle = std::atan(c.tan_spread);
    f.tan_a = c.tan_spread;
    f.sin_a = std::sin(f.half_angle);
    f.cos_a = std::cos(f.half_angle);
    f.inv_cos_a = 1.0 / f.cos_a;
    const double s = std::sin(0.5 * f.half_angle);
    f.versin_a = 2.0 * s * s;
    f.cap_area = 2.0 * M_PI * f.versin_a;
    f.z_near = c.virtual_offset + c.t_min;
    f.z_far = c.virtual_offset + c.t_max;
    return f;
  }
};

}  // namespace ct
