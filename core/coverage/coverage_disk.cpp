// Planar geometry of the unit disk (the cone's cross-section in normalized tangent
// coordinates): circular segments and lens centroids. The centroids of all three shapes are
// planar moments in these coordinates; the approx method measures areas here too.
#include <algorithm>
#include <cmath>

#include "core/coverage/coverage_detail.h"

namespace ct::coverage_detail {

double u_minus_sin_u(double u) {
  // Below 1 the difference keeps at most 1/6 of u's bits; the series converges fast there
  // (last term u^19/19! < 1e-17 of u^3/6). Above 1, u - sin u >= 0.16 u: subtract directly.
  if (u >= 1.0) return u - std::sin(u);
  // (-1)^(k+1) / (2k+1)!, k = 1..9
  constexpr double kCoef[] = {1.0 / 6.0,
                              -1.0 / 120.0,
                              1.0 / 5040.0,
                              -1.0 / 362880.0,
                              1.0 / 39916800.0,
                              -1.0 / 6227020800.0,
                              1.0 / 1307674368000.0,
                              -1.0 / 355687428096000.0,
                              1.0 / 121645100408832000.0};
  const double u2 = u * u;
  double s = kCoef[8];
  for (int k = 7; k >= 0; --k) s = kCoef[k] + u2 * s;
  return u * u2 * s;
}

DiskSegment unit_disk_segment(double delta) {
  delta = std::min(1.0, std::max(-1.0, delta));
  const double s2 = (1.0 - delta) * (1.0 + delta);  // half-chord^2, no cancellation at |delta| ~ 1
  const double s = std::sqrt(s2);
  DiskSegment seg;
  seg.moment = (2.0 / 3.0) * s2 * s;  // integral of x over {x >= delta}, for either sign of delta
  // The minor segment beyond |delta| has area phi - sin(phi) cos(phi) = (u - sin u)/2, u = 2 phi.
  const double minor = 0.5 * u_minus_sin_u(2.0 * std::atan2(s, std::fabs(delta)));
  seg.area = delta >= 0 ? minor : kPi - minor;
  return seg;
}

double unit_disk_lens_centroid(double lo, double hi) {
  // A very large disk is a half-plane within rounding: its centre would be far away and the
  // moment about it a difference of huge numbers.
  if (!(hi - lo < 2e4)) {
    const DiskSegment seg = unit_disk_segment(lo);
    return seg.area > 0 ? seg.moment / seg.area : 0.5 * (lo + 1.0);
  }
  const double r2 = 0.5 * (hi - lo), c2 = 0.5 * (hi + lo);
  if (c2 < 0) return -unit_disk_lens_centroid(-hi, -lo);  // below, the other disk is on +e
  if (lo >= -1.0 && hi <= 1.0) return c2;                 // the second disk lies inside the unit disk
  if (lo <= -1.0 && hi >= 1.0) return 0.0;                // the unit disk lies inside the second disk
  // Radical line x_r = (c2^2 + 1 - r2^2) / (2 c2), with c2^2 - r2^2 = lo hi: no cancellation
  // when r2 is much larger than 1.
  const double x_r = (lo * hi + 1.0) / (2.0 * c2);
  const DiskSegment s1 = unit_disk_segment(x_r);              // unit disk beyond the chord
  const DiskSegment s2 = unit_disk_segment((c2 - x_r) / r2);  // second disk, mirrored
  const double a2 = r2 * r2 * s2.area;
  const double m2 = c2 * a2 - r2 * r2 * r2 * s2.moment;
  const double area = s1.area + a2;
  return area > 0 ? (s1.moment + m2) / area : 0.5 * (std::max(lo, -1.0) + std::min(hi, 1.0));
}

}  // namespace ct::coverage_detail
