// Cone vs sphere: the quick in/out test, the exact coverage (overlap of the cone's cap and
// the sphere's silhouette cap, in solid angle), the shading point and the mask test.
//
// Numerics. Everything is derived from the centre in frame coordinates (x, y, z), rho =
// |(x, y)|, d = |c| and the tangent length L = sqrt(d^2 - R^2) (see view_sphere for its
// cancellation-free forms); no angle is formed as a difference of large angles:
//  - the gap g = gamma - beta (axis to silhouette) from sin g = (rho - R)(rho + R) /
//    (rho L + z R) (z > 0; for z <= 0 the direct (rho L - z R) / d^2 has no cancellation) and
//    cos g = (z L + rho R) / d^2: at a = 1e-9 the lens depends on g to 1e-9 relative;
//  - the chord between the two boundary circles at distance h1 from the axis,
//    tan h1 = ((L - z) + z versin_a) / (cos_a rho), i.e. (cos beta - cos a cos gamma) /
//    (cos a sin gamma) with cos beta - cos gamma = (L - z)/d written as
//    (rho - R)(rho + R) / ((L + z) d) when z > 0;
//  - each cap's part beyond that chord from cap_segment_from_chord (quadrature where the
//    closed form would cancel).
#include <algorithm>
#include <cmath>

#include "core/coverage/coverage_detail.h"

namespace ct {

using namespace coverage_detail;

namespace coverage_detail {

SphereView view_sphere(const ConeFrame& cone, const Vec3& center, double radius) {
  SphereView s;
  const Vec3 c = cone.frame.to_local(center - cone.apex);
  s.x = c.x, s.y = c.y, s.z = c.z, s.radius = radius;
  s.rho = std::sqrt(c.x * c.x + c.y * c.y);
  s.d = std::sqrt(s.rho * s.rho + c.z * c.z);
  if (s.d <= radius) {
    s.apex_inside = true;
    return s;
  }
  const double R = radius, rho = s.rho, z = c.z, d2 = s.d * s.d;
  const bool rho_ge_r = rho >= R;
  // L^2 = d^2 - R^2 = (rho - R)(rho + R) + z^2: two positive terms when rho >= R (a big
  // sphere grazing the axis: d - R would cancel); otherwise only d ~ R cancels, which is the
  // input's own uncertainty (the apex within rounding of the surface).
  s.tangent = std::sqrt(rho_ge_r ? (s.rho - R) * (s.rho + R) + c.z * c.z : (s.d - R) * (s.d + R));
  const double L = s.tangent;
  s.sin_gap = z > 0 ? (rho - R) * (rho + R) / (rho * L + z * R) : (rho * L - z * R) / d2;
  s.cos_gap = (z * L + rho * R) / d2;
  return s;
}

CapOverlap classify_sphere(const ConeFrame& cone, const SphereView& s) {
  // Each difference stays in (-pi, pi): g in (-pi/2, pi), a in (0, pi/2), and
  // gamma + beta < 2 beta + a < pi + a once |g| < a.
  const double sa = cone.sin_a, ca = cone.cos_a;
  if (s.sin_gap * ca - s.cos_gap * sa >= 0) return CapOverlap::disjoint;     // g >= a
  if (s.sin_gap * ca + s.cos_gap * sa <= 0) return CapOverlap::cone_inside;  // g <= -a
  // sin and cos of gamma + beta, times d^2.
  const double sin_far = s.rho * s.tangent + s.z * s.radius, cos_far = s.z * s.tangent - s.rho * s.radius;
  if (sin_far * ca - cos_far * sa <= 0) return CapOverlap::silhouette_inside;  // gamma + beta <= a
  return CapOverlap::lens;
}

double silhouette_over_cone(const ConeFrame& cone, const SphereView& s) {
  const double versin_b = s.radius * s.radius / (s.d * (s.d + s.tangent));  // 1 - L/d, no cancellation
  return std::min(1.0, versin_b / cone.versin_a);
}

double sphere_fraction_exact(const ConeFrame& cone, const SphereView& s) {
  switch (classify_sphere(cone, s)) {
    case CapOverlap::disjoint: return 0.0;
    case CapOverlap::cone_inside: return 1.0;
    case CapOverlap::silhouette_inside: return silhouette_over_cone(cone, s);
    case CapOverlap::lens: break;
  }
  const double R = s.radius, d = s.d, L = s.tangent, z = s.z, rho = s.rho;
  // Lens. Chord at h1 from the axis (towards the centre): sin h1, cos h1 from tan h1.
  const double l_minus_z = z > 0 ? (rho - R) * (rho + R) / (L + z) : L - z;
  const double num = l_minus_z + z * cone.versin_a;
  const double den = cone.cos_a * rho;
  const double hyp = std::sqrt(num * num + den * den);
  if (!(hyp > 0)) return 0.0;
  const double sh1 = num / hyp, ch1 = den / hyp;
  // sin(a - h1) sin(a + h1) = (sin a cos h1)^2 - (cos a sin h1)^2 = sin^2(l) cos^2(h1):
  // rounding can push it below 0 at tangency, where the lens degenerates continuously.
  const double p = cone.sin_a * ch1, q = cone.cos_a * sh1;
  const double y1 = std::sqrt(std::max((p - q) * (p + q), 0.0));
  // The chord seen from the sphere's centre: h2 = gamma - h1.
  const double sg = rho / d, cg = z / d;
  const double sh2 = sg * ch1 - cg * sh1, ch2 = cg * ch1 + sg * sh1;
  const double y2 = ch1 > 0 ? std::max(y1 * ch2 / ch1, 0.0) : 0.0;
  const double x2 = (L / d) * sh2;
  const double t_a = tan2_half_from_versin(cone.versin_a);
  const double t_b = R * R / ((d + L) * (d + L));  // tan^2(beta/2) = (d - L)/(d + L)
  const double area = cap_segment_from_chord(t_a, y1, q) + cap_segment_from_chord(t_b, y2, x2);
  return std::min(1.0, std::max(0.0, area / cone.cap_area));
}

TangentPoint sphere_centroid(const ConeFrame& cone, const SphereView& s) {
  if (!(s.rho > 0)) return {};
  // The covered part is symmetric about the line through the axis and the centre, and
  // convex; on that line it is exactly [max(lo, -1), min(hi, 1)] with lo = tan(g) / T and
  // hi = tan(gamma + beta) / T (or +inf past the horizon). The silhouette is modelled as the
  // disk spanning [lo, hi] (exact for thin cones), its planar lens centroid clamped there.
  const double T = cone.tan_a, R = s.radius, L = s.tangent, z = s.z, rho = s.rho;
  const double lo = s.sin_gap / (s.cos_gap * T);
  const double cos_far = z * L - rho * R;  // cos(gamma + beta) d^2
  const double hi = cos_far > 0 ? (rho * L + z * R) / (cos_far * T) : INFINITY;
  const double lo_c = std::max(lo, -1.0), hi_c = std::min(hi, 1.0);
  double c = unit_disk_lens_centroid(lo, hi);
  if (!(c > lo_c && c < hi_c)) c = 0.5 * (lo_c + hi_c);
  return {c * s.x / rho, c * s.y / rho};
}

}  // namespace coverage_detail

bool inout_sphere(const ConeFrame& cone, const Vec3& center, double radius) {
  // The paper's test: miss when SEP > T tan A + R / cos A. It is exact for the infinite
  // double cone, hence conservative for ours; a sphere entirely behind the apex plane is seen
  // by no direction of the cone (a < pi/2). The slack covers the kernels' rounding.
  const Vec3 c = center - cone.apex;
  const double t = dot(c, cone.frame.w);
  const Vec3 off = c - cone.frame.w * t;
  const double sep2 = dot(off, off);
  const double reach = t * cone.tan_a + radius * cone.inv_cos_a;
  // Miss when sep > reach + slack, slack = 1e-12 (sep + |t| tan A + R / cos A), i.e. when
  // sep (1 - 1e-12) > rhs = reach + 1e-12 (|t| tan A + R / cos A): compared squared, without
  // the square root (a candidate test runs for every primitive the accelerator proposes).
  const double rhs = reach + 1e-12 * (std::fabs(t) * cone.tan_a + radius * cone.inv_cos_a);
  constexpr double kShrink = (1.0 - 1e-12) * (1.0 - 1e-12);
  if (rhs < 0 || sep2 * kShrink > rhs * rhs) return false;
  return !(t < -radius * (1.0 + 1e-12));
}

Coverage coverage_sphere(const ConeFrame& cone, const Vec3& center, double radius, CoverageMethod method,
                         bool want_mask) {
  const SphereView s = view_sphere(cone, center, radius);
  Coverage out;
  if (s.apex_inside) {
    out.fraction = 1.0;
    out.mask = want_mask ? kFullMask : 0;
    return out;
  }
  if (!(cone.tan_a > 0)) {  // a ray: is the axis inside the silhouette?
    out.fraction = s.sin_gap < 0 ? 1.0 : 0.0;
    out.mask = want_mask && out.fraction > 0 ? kFullMask : 0;
    return out;
  }
  if (method == CoverageMethod::approx) {
    out = sphere_approx(cone, s);
  } else {
    out.fraction = sphere_fraction_exact(cone, s);
    if (out.fraction > 0 && out.fraction < 1) {
      const TangentPoint c = sphere_centroid(cone, s);
      out.cx = c.x, out.cy = c.y;
    }
  }
  if (want_mask)
    out.mask = mask_by_fraction(out.fraction, [&] { return sphere_mask(cone, SphereSampleTest(cone, s)); });
  return out;
}

}  // namespace ct
