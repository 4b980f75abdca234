// Spherical cap segments: the solid angle of the part of a cap cut off by a great circle.
// Both exact kernels that meet a cap boundary use it: the sphere (lens = one segment of each
// cap) and the plane (its horizon is a great circle).
//
// For a cap of angular radius rho (t = tan^2(rho/2)) and a chord subtending psi at the
// centre, S = psi (1 - cos rho) - E, E the isosceles spherical triangle (centre, chord ends):
//   S = 2 t psi / (1 + t) - 2 atan2(t sin psi, 1 + t cos psi).
// Both terms are ~ t psi while S ~ t psi^3: the difference loses psi^-2 in relative terms,
// which matters when a big cap's thin segment is divided by a tiny cone's cap. Below
// psi = pi/2 we integrate instead: dS/dpsi = 2t(1-t)/(1+t) (1 - cos psi)/(1 + 2t cos psi + t^2),
// and with w = tan(s/2) the integrand becomes the rational 4w^2 / ((1+w^2)(A + B w^2)),
// A = (1+t)^2, B = (1-t)^2: positive, trig-free, with its nearest poles at w = +-i (distance
// 1 from [0, 1]), so a 16-point Gauss-Legendre rule is exact to ~1e-21 relative for w <= 1.
#include <algorithm>
#include <cmath>

#include "core/coverage/coverage_detail.h"

namespace ct::coverage_detail {
namespace {

// 16-point Gauss-Legendre rule on [-1, 1], positive nodes (Newton on P16 in 50-digit
// arithmetic); the rule is symmetric.
constexpr double kGaussX[8] = {9.89400934991649938510e-01, 9.44575023073232600268e-01, 8.65631202387831755196e-01,
                               7.55404408355002998654e-01, 6.17876244402643770570e-01, 4.58016777657227369680e-01,
                               2.81603550779258915426e-01, 9.50125098376374405129e-02};
constexpr double kGaussW[8] = {2.71524594117540964133e-02, 6.22535239386478936319e-02, 9.51585116824927856882e-02,
                               1.24628971255533876894e-01, 1.49595988816576735969e-01, 1.69156519395002535866e-01,
                               1.82603415044923583777e-01, 1.89450610455068502169e-01};

// Segment for a chord of half-angle phi <= pi/4, given w_end = tan(phi) in [0, 1].
double segment_by_quadrature(double t, double w_end) {
  const double A = (1.0 + t) * (1.0 + t), B = (1.0 - t) * (1.0 - t);
  const double half = 0.5 * w_end;
  double sum = 0;
  for (int k = 0; k < 8; ++k) {
    for (double sign : {-1.0, 1.0}) {
      const double w = half * (1.0 + sign * kGaussX[k]);
      const double w2 = w * w;
      sum += kGaussW[k] * w2 / ((1.0 + w2) * (A + B * w2));
    }
  }
  return 8.0 * t * (1.0 - t) / (1.0 + t) * half * sum;
}

// Segment for a chord of half-angle phi = atan2(y, x) in [pi/4, pi/2]: the closed form,
// whose two terms no longer cancel much there (psi - sin psi >= 0.36 psi). sin psi and
// cos psi come from (y, x) directly.
double segment_closed_form(double t, double y, double x) {
  const double psi = 2.0 * std::atan2(y, x);
  const double inv = 1.0 / (x * x + y * y);
  const double sin_psi = 2.0 * x * y * inv, cos_psi = (x - y) * (x + y) * inv;
  return 2.0 * t * psi / (1.0 + t) - 2.0 * std::atan2(t * sin_psi, 1.0 + t * cos_psi);
}

// Segment for the chord of half-angle phi = atan2(y, x), y >= 0, phi <= pi/2 (x >= 0).
double minor_segment(double t, double y, double x) {
  if (!(y > 0)) return 0.0;  // a chord of zero length (tangency), also when x = 0
  if (y <= x) return segment_by_quadrature(t, y / x);
  return segment_closed_form(t, y, x);
}

}  // namespace

// Half-angle phi = atan2(y, x) with y = sin(l) cos(delta) >= 0, x = cos(rho) sin(delta);
// for psi > pi (x < 0) the segment is the cap minus the segment of the reflected chord.
double cap_segment_from_chord(double t, double y, double x) {
  if (x >= 0) return minor_segment(t, y, x);
  return cap_solid_angle(t) - minor_segment(t, y, -x);
}

double cap_segment_solid_angle(double t, double psi) {
  if (psi <= 0) return 0;
  if (psi >= kTwoPi) return cap_solid_angle(t);
  const double phi = 0.5 * psi;
  return cap_segment_from_chord(t, std::sin(phi), std::cos(phi));
}

}  // namespace ct::coverage_detail
