// Cone: a ray extended by a spread angle and a virtual origin (Amanatides 1984).
// The apex lies `virtual_offset` behind `origin` along the axis; the radius at distance t
// from the origin along the axis is (t + virtual_offset) * tan_spread. The spread is the
// half angle, axis to boundary, as in the paper.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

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
};

// What every coverage kernel needs about one cone, computed once per cone so that the
// per-primitive tests cost a few multiplications (the paper precomputes tan A, 1/cos A).
// All angular quantities refer to the apex. `z_near`/`z_far` bound the useful depth
// measured along the axis from the apex.
struct ConeFrame {
  Vec3 apex;
  Frame frame;        // frame.w is the axis
  double half_angle;  // a, in [0, pi/2)
  double tan_a, sin_a, cos_a, inv_cos_a;
  double versin_a;  // 1 - cos a, as 2 sin^2(a/2): exact for tiny a
  double cap_area;  // solid angle of the cone, 2 pi (1 - cos a)
  double z_near, z_far;

  static ConeFrame from(const Cone& c) {
    ConeFrame f;
    f.apex = c.apex();
    f.frame = Frame::from_w(c.dir);
    const Spread& a = spread_of(c.tan_spread);
    f.half_angle = a.half_angle;
    f.tan_a = c.tan_spread;
    f.sin_a = a.sin_a;
    f.cos_a = a.cos_a;
    f.inv_cos_a = a.inv_cos_a;
    f.versin_a = a.versin_a;
    f.cap_area = a.cap_area;
    f.z_near = c.virtual_offset + c.t_min;
    f.z_far = c.virtual_offset + c.t_max;
    return f;
  }

 private:
  // The trigonometry of a spread. Every primary cone of an image has the same one, so each
  // thread keeps the last it computed (keyed by the bits of tan a: the same values as a
  // recomputation) and a render takes four transcendental calls per thread, not per cone.
  struct Spread {
    uint64_t tan_bits = ~0ull;  // a NaN (whose trigonometry is NaN, as stored)
    double half_angle = NAN, sin_a = NAN, cos_a = NAN, inv_cos_a = NAN, versin_a = NAN, cap_area = NAN;
  };
  static const Spread& spread_of(double tan_a) {
    thread_local Spread last;
    const uint64_t bits = std::bit_cast<uint64_t>(tan_a);
    if (bits != last.tan_bits) {
      last.tan_bits = bits;
      last.half_angle = std::atan(tan_a);
      last.sin_a = std::sin(last.half_angle);
      last.cos_a = std::cos(last.half_angle);
      last.inv_cos_a = 1.0 / last.cos_a;
      const double s = std::sin(0.5 * last.half_angle);
      last.versin_a = 2.0 * s * s;
      last.cap_area = 2.0 * M_PI * last.versin_a;
    }
    return last;
  }
};

// Where a cone meets the plane through `point` with unit `normal`. When the plane lies
// ahead of the apex and is steeper than the cone's rim (|n.w| > tan a |n x w|, by a margin of
// 1e-6 of |n.w|), the cone cuts an ellipse from it, whose points lie at axial depths from
// `near` to `far`; the axis crosses it at `axis`. `distance` is the apex's distance from
// the plane and `steep` the rate at which `far` grows with it (far = distance / steep).
struct ConePlaneSpan {
  bool bounded = false;
  double axis = 0, near = 0, far = INFINITY, distance = 0, steep = 0;
};
inline ConePlaneSpan cone_plane_span(const ConeFrame& cone, const Vec3& normal, const Vec3& point) {
  ConePlaneSpan s;
  const double h = dot(normal, point - cone.apex);
  const double nw = dot(normal, cone.frame.w);
  const double nu = dot(normal, cone.frame.u), nv = dot(normal, cone.frame.v);
  const double nr = std::sqrt(nu * nu + nv * nv);  // |n| = 1: no overflow for hypot to guard
  s.steep = std::fabs(nw) - cone.tan_a * nr;
  if (!(h * nw > 0) || !(s.steep > 1e-6 * std::fabs(nw))) return s;
  s.bounded = true;
  s.distance = std::fabs(h);
  s.axis = h / nw;
  s.near = s.distance / (std::fabs(nw) + cone.tan_a * nr);
  s.far = s.distance / s.steep;
  return s;
}

}  // namespace ct
