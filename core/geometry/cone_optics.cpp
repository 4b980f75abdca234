#include "core/geometry/cone_optics.h"

#include <algorithm>
#include <cmath>

namespace ct {

namespace {

// Below this, |cos| of the incidence angle is taken as this: grazing incidence at 1e-300
// rad still gives finite terms (the rate is then clamped to kMaxBeamRate anyway).
constexpr double kMinCos = 1e-300;

// width * curvature * factor, 0 where either of the first two is (a factor may be huge).
double bend(double width, double curvature, double factor) {
  if (width == 0 || curvature == 0) return 0;
  const double b = width * curvature * factor;
  return std::isfinite(b) ? b : std::copysign(INFINITY, curvature);
}

// The rate grown by `extra` radians of half angle and kept within +-kMaxBeamRate. The
// sight lines of a diverging beam spread by `extra` each (ray mode's rays over the cap)
// fill the convolution of the two disks of directions, whose radius by its second moment
// is their root sum of squares, not their sum (as shadow cones' matched start radius); a
// converging beam's half angle simply grows.
double spread_rate(double rate, double extra) {
  if (!(rate == rate)) rate = kMaxBeamRate;  // NaN from inf - inf: as wide as allowed
  rate = std::clamp(rate, -kMaxBeamRate, kMaxBeamRate);
  if (extra > 0) {
    const double a = std::atan(rate);
    const double half = a > 0 ? std::hypot(a, extra) : a + extra;
    rate = half < std::atan(kMaxBeamRate) ? std::tan(half) : kMaxBeamRate;
  }
  return std::clamp(rate, -kMaxBeamRate, kMaxBeamRate);
}

// The normal on the incoming beam's side, and |cos| of the incidence angle.
Vec3 facing(const Vec3& dir, const Vec3& normal, double* cos_in) {
  const double c = dot(dir, normal);
  *cos_in = std::clamp(std::fabs(c), kMinCos, 1.0);
  return c < 0 ? normal : -normal;
}

}  // namespace

Beam beam_at(const Cone& c, double t) {
  return {c.origin + c.dir * t, c.dir, (t + c.virtual_offset) * c.tan_spread, c.tan_spread};
}

Vec3 reflect_dir(const Vec3& dir, const Vec3& normal) { return dir - normal * (2 * dot(dir, normal)); }

Beam reflect_beam(const Beam& in, const Vec3& normal, double curvature, double extra_spread) {
  double cos_i;
  const Vec3 n = facing(in.dir, normal, &cos_i);
  Beam out;
  out.point = in.point;
  out.dir = normalize(reflect_dir(in.dir, n));
  out.width = in.width;
  // The mean of the tangential and sagittal rates: rate + w k (1 / cos i + cos i).
  out.rate = spread_rate(in.rate + bend(in.width, curvature, 1 / cos_i + cos_i), extra_spread);
  return out;
}

std::optional<Beam> refract_beam(const Beam& in, const Vec3& normal, double curvature, double n_in, double n_out,
                                 double extra_spread) {
  double cos_i;
  const Vec3 n = facing(in.dir, normal, &cos_i);
  const double eta = n_in / n_out;
  const double sin2_r = eta * eta * std::max(0.0, 1 - cos_i * cos_i);
  if (!(sin2_r < 1)) return std::nullopt;
  const double cos_r = std::max(std::sqrt(1 - sin2_r), kMinCos);
  Beam out;
  out.point = in.point;
  out.dir = normalize(in.dir * eta + n * (eta * cos_i - cos_r));
  // The surface's power for this pair of angles, (n' cos r - n cos i) k, per unit width.
  const double power = n_out * cos_r - n_in * cos_i;
  const double sagittal = (n_in * in.rate - bend(in.width, curvature, power)) / n_out;
  const double tangential = (n_in * cos_i * in.rate - bend(in.width, curvature, power / cos_i)) / (n_out * cos_r);
  out.width = in.width * std::sqrt(cos_r / cos_i);
  if (!std::isfinite(out.width)) out.width = in.width;  // grazing to rounding: nothing better known
  out.rate = spread_rate(0.5 * (sagittal + tangential), extra_spread);
  return out;
}

double fresnel_dielectric(double cos_in, double n_in, double n_out) {
  const double ci = std::clamp(std::fabs(cos_in), 0.0, 1.0);
  const double sin_t = n_in / n_out * std::sqrt(std::max(0.0, 1 - ci * ci));
  if (!(sin_t < 1)) return 1;
  const double ct = std::sqrt(1 - sin_t * sin_t);
  const double rs = (n_in * ci - n_out * ct) / (n_in * ci + n_out * ct);
  const double rp = (n_out * ci - n_in * ct) / (n_out * ci + n_in * ct);
  return std::clamp(0.5 * (rs * rs + rp * rp), 0.0, 1.0);
}

BeamCones beam_cones(const Beam& b, double length, double max_apex) {
  BeamCones out;
  const double least = b.width / max_apex;
  if (!(b.rate <= -least) || b.width == 0) {
    // Diverging, or parallel to within `least`: one cone whose apex lies behind.
    const double rate = b.width == 0 ? std::max(b.rate, 0.0) : std::max(b.rate, least);
    Cone& c = out.part[out.count++].cone;
    c.origin = b.point;
    c.dir = b.dir;
    c.tan_spread = rate;
    c.virtual_offset = rate > 0 ? b.width / rate : 0;
    c.t_max = length;
    return out;
  }
  const double focus = b.width / -b.rate;
  const Vec3 at = b.point + b.dir * focus;
  BeamCone& ahead = out.part[out.count++];
  ahead.reversed = true;
  ahead.cone.origin = at;
  ahead.cone.dir = -b.dir;
  ahead.cone.tan_spread = -b.rate;
  ahead.cone.t_min = std::max(0.0, focus - length);
  ahead.cone.t_max = focus;
  if (focus < length) {
    Cone& past = out.part[out.count++].cone;
    past.origin = at;
    past.dir = b.dir;
    past.tan_spread = -b.rate;
    past.t_max = length - focus;
  }
  return out;
}

}  // namespace ct
