// Cone optics (core/geometry/cone_optics.h) against exact ray optics: a ring of rays on the
// cone's rim, each reflected or refracted exactly where it meets the true sphere, gives the
// outgoing beam's width and rate in the plane of incidence and across it; against the
// mirror and lens equations' closed forms; and at the extremes.
#include "core/geometry/cone_optics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ct {
namespace {

constexpr double kDeg = M_PI / 180;

// Where the ray from `o` along unit `d` first meets the sphere (centre c, radius r) from
// outside (or, from inside, leaves it).
Vec3 hit_sphere(const Vec3& o, const Vec3& d, const Vec3& c, double r) {
  const Vec3 oc = o - c;
  const double b = dot(oc, d), q = dot(oc, oc) - r * r;
  const double root = std::sqrt(b * b - q);
  const double t = q > 0 ? -b - root : -b + root;
  return o + d * t;
}

// Snell's law on one ray, or a zero vector past the critical angle.
Vec3 snell(const Vec3& d, Vec3 n, double n_in, double n_out) {
  if (dot(d, n) > 0) n = -n;
  const double ci = -dot(d, n), eta = n_in / n_out;
  const double s2 = eta * eta * (1 - ci * ci);
  if (s2 >= 1) return {};
  return normalize(d * eta + n * (eta * ci - std::sqrt(1 - s2)));
}

// The outgoing beam of exact rays: widths and rates in the plane of incidence (t) and
// across it (s), as first Fourier coefficients over the rim of the outgoing rays' offsets
// and deviations from the outgoing axis, in the plane normal to that axis through the hit.
struct RimBeam {
  Vec3 axis;
  double width_t, width_s, rate_t, rate_s;
};

// A cone whose apex lies `distance` before the sphere (centre 0, radius `radius`), its axis
// meeting the sphere at `incidence` from the normal, half angle `half`, reflected (n_out
// 0) or refracted from n_in into n_out; from inside the sphere where `inside`.
RimBeam exact_rim(double radius, double incidence, double distance, double half, double n_in, double n_out,
                  bool inside = false) {
  const Vec3 centre{0, 0, 0};
  const Vec3 p = inside ? Vec3{0, 0, -radius} : Vec3{0, 0, radius};  // the axis's hit
  const Vec3 outward = normalize(p - centre);
  const Vec3 facing = inside ? -outward : outward;  // toward the incoming side
  // The axis comes in at `incidence` from the facing normal, in the x-z plane.
  const Vec3 d = normalize(facing * -std::cos(incidence) + Vec3{std::sin(incidence), 0, 0});
  const Vec3 apex = p - d * distance;
  auto outgoing = [&](const Vec3& dir, const Vec3& at) {
    const Vec3 n = normalize(at - centre);
    return n_out == 0 ? normalize(dir - n * (2 * dot(dir, n))) : snell(dir, n, n_in, n_out);
  };
  RimBeam b{};
  b.axis = outgoing(d, p);
  const Vec3 s_axis{0, 1, 0};  // across the plane of incidence (x-z)
  const Vec3 t_in = normalize(cross(s_axis, d));
  const Vec3 t_out = normalize(cross(s_axis, b.axis));
  const int n = 256;
  for (int j = 0; j < n; ++j) {
    const double phi = 2 * M_PI * (j + 0.5) / n;
    const Vec3 dir = normalize(d + (t_in * std::cos(phi) + s_axis * std::sin(phi)) * std::tan(half));
    const Vec3 q = hit_sphere(apex, dir, centre, radius);
    const Vec3 r = outgoing(dir, q);
    // Along the outgoing ray to the plane through p normal to the outgoing axis.
    const Vec3 at = q + r * (dot(p - q, b.axis) / dot(r, b.axis));
    const Vec3 off = at - p, dev = r / dot(r, b.axis) - b.axis;
    b.width_t += 2 * dot(off, t_out) * std::cos(phi) / n;
    b.width_s += 2 * dot(off, s_axis) * std::sin(phi) / n;
    b.rate_t += 2 * dot(dev, t_out) * std::cos(phi) / n;
    b.rate_s += 2 * dot(dev, s_axis) * std::sin(phi) / n;
  }
  // A mirror turns the plane of incidence's orientation over: the rim's offsets there come
  // out against t_out, its deviations with them.
  if (b.width_t < 0) {
    b.width_t = -b.width_t;
    b.rate_t = -b.rate_t;
  }
  return b;
}

// The same cone as a Beam at its axis's hit.
Beam incoming(double radius, double incidence, double distance, double half, bool inside = false) {
  const Vec3 p = inside ? Vec3{0, 0, -radius} : Vec3{0, 0, radius};
  const Vec3 facing = inside ? Vec3{0, 0, 1} : Vec3{0, 0, 1};
  Beam b;
  b.point = p;
  b.dir = normalize(facing * -std::cos(incidence) + Vec3{std::sin(incidence), 0, 0});
  b.width = distance * std::tan(half);
  b.rate = std::tan(half);
  return b;
}

TEST(ConeOptics, AFlatMirrorKeepsTheSpreadAndMirrorsTheApex) {
  Cone c;
  c.origin = {0, 0, 5};
  c.dir = normalize(Vec3{1, 0, -1});
  c.tan_spread = 0.01;
  c.virtual_offset = 2;
  const double t = 5 * std::sqrt(2.0);  // to the floor z = 0
  const Beam in = beam_at(c, t);
  EXPECT_NEAR(in.point.z, 0, 1e-12);
  const Beam out = reflect_beam(in, {0, 0, 1}, 0);
  EXPECT_EQ(out.rate, in.rate);
  EXPECT_EQ(out.width, in.width);
  const BeamCones cones = beam_cones(out, 100, 1e6);
  ASSERT_EQ(cones.count, 1);
  const Vec3 apex = cones.part[0].cone.apex(), mirrored{c.apex().x, c.apex().y, -c.apex().z};
  EXPECT_NEAR(length(apex - mirrored), 0, 1e-9);
}

// A dull reflection's extra spread: a diverging beam's sight lines, each turned by up to
// the extra half angle, fill the convolution of the two disks of directions, whose radius
// by its second moment is the root sum of squares of theirs; a converging beam's half
// angle grows by it (towards parallel, then diverging).
TEST(ConeOptics, ExtraSpreadAddsInQuadratureToADivergingBeam) {
  const Beam diverging{{0, 0, 0}, normalize(Vec3{1, 0, -1}), 0.01, std::tan(0.1)};
  const Beam out = reflect_beam(diverging, {0, 0, 1}, 0, 0.2);
  EXPECT_NEAR(std::atan(out.rate), std::hypot(0.1, 0.2), 1e-12);
  EXPECT_EQ(out.width, diverging.width);
  const Beam converging{{0, 0, 0}, normalize(Vec3{1, 0, -1}), 0.01, -std::tan(0.1)};
  EXPECT_NEAR(std::atan(reflect_beam(converging, {0, 0, 1}, 0, 0.2).rate), 0.1, 1e-12);
  // A parallel beam takes the extra spread as it is; past 80 degrees it is held there.
  const Beam parallel{{0, 0, 0}, normalize(Vec3{1, 0, -1}), 0.01, 0};
  EXPECT_NEAR(std::atan(reflect_beam(parallel, {0, 0, 1}, 0, 0.2).rate), 0.2, 1e-12);
  EXPECT_EQ(reflect_beam(diverging, {0, 0, 1}, 0, 1.5).rate, kMaxBeamRate);
}

TEST(ConeOptics, ASphericalMirrorAtNormalIncidenceFollowsTheMirrorEquation) {
  // Convex, radius 5, source 10 away: 1/s' = 1/10 + 2/5, a virtual image 2 behind.
  const Beam in = incoming(5, 0, 10, 1e-3);
  const Beam out = reflect_beam(in, {0, 0, 1}, 1.0 / 5);
  EXPECT_NEAR(out.width / out.rate, 2, 1e-9);
  EXPECT_NEAR(out.dir.z, 1, 1e-12);
  // Concave (seen from inside), radius 5, source 10 away: 1/s' = 2/5 - 1/10, a real image
  // 10/3 ahead.
  const Beam inside = reflect_beam(incoming(5, 0, 10, 1e-3, true), {0, 0, 1}, -1.0 / 5);
  EXPECT_LT(inside.rate, 0);
  EXPECT_NEAR(inside.width / -inside.rate, 10.0 / 3, 1e-9);
}

TEST(ConeOptics, ObliqueReflectionMatchesExactRaysOnTheSphere) {
  for (double incidence : {0.0, 30 * kDeg, 60 * kDeg, 80 * kDeg}) {
    SCOPED_TRACE(incidence);
    const double radius = 5, distance = 10, half = 1e-5;
    const RimBeam exact = exact_rim(radius, incidence, distance, half, 1, 0);
    // Coddington: V_t = V + 2k / cos i, V_s = V + 2k cos i, both widths unchanged.
    const double w = distance * std::tan(half), v = 1 / distance, k = 1 / radius, ci = std::cos(incidence);
    EXPECT_NEAR(exact.width_t, w, 1e-3 * w);
    EXPECT_NEAR(exact.width_s, w, 1e-3 * w);
    EXPECT_NEAR(exact.rate_t, w * (v + 2 * k / ci), 1e-3 * exact.rate_t);
    EXPECT_NEAR(exact.rate_s, w * (v + 2 * k * ci), 1e-3 * exact.rate_s);
    const Beam out = reflect_beam(incoming(radius, incidence, distance, half), {0, 0, 1}, k);
    EXPECT_NEAR(length(out.dir - exact.axis), 0, 1e-12);
    EXPECT_NEAR(out.width, w, 1e-12);
    EXPECT_NEAR(out.rate, 0.5 * (exact.rate_t + exact.rate_s), 1e-3 * out.rate);
  }
}

TEST(ConeOptics, ObliqueRefractionMatchesExactRaysOnTheSphere) {
  for (double incidence : {0.0, 30 * kDeg, 60 * kDeg}) {
    for (bool inside : {false, true}) {
      SCOPED_TRACE(::testing::Message() << incidence << (inside ? " from inside" : " from outside"));
      const double radius = 5, distance = inside ? 4 : 10, half = 1e-5;
      // Into glass from outside; out of it from inside (below its critical angle, 41.8 deg).
      const double n_in = inside ? 1.5 : 1, n_out = inside ? 1 : 1.5;
      const double inc = inside ? std::min(incidence, 35 * kDeg) : incidence;
      const RimBeam exact = exact_rim(radius, inc, distance, half, n_in, n_out, inside);
      const double k = (inside ? -1 : 1) / radius;
      const auto out = refract_beam(incoming(radius, inc, distance, half, inside), {0, 0, 1}, k, n_in, n_out);
      ASSERT_TRUE(out.has_value());
      EXPECT_NEAR(length(out->dir - exact.axis), 0, 1e-12);
      EXPECT_NEAR(out->width, std::sqrt(exact.width_t * exact.width_s), 1e-3 * out->width);
      EXPECT_NEAR(out->rate, 0.5 * (exact.rate_t + exact.rate_s), 1e-3 * std::fabs(out->rate) + 1e-12);
    }
  }
}

TEST(ConeOptics, AConcaveMirrorFocusesAParallelBeamAtHalfItsRadius) {
  Beam in;
  in.point = {0, 0, -5};
  in.dir = {0, 0, -1};
  in.width = 0.01;
  in.rate = 0;
  const Beam out = reflect_beam(in, {0, 0, 1}, -1.0 / 5);
  ASSERT_LT(out.rate, 0);
  EXPECT_NEAR(out.width / -out.rate, 2.5, 1e-12);
  const BeamCones cones = beam_cones(out, 10, 1e6);
  ASSERT_EQ(cones.count, 2);
  // Up to the focus the cone's apex is the focus and its axis points back at the mirror.
  const BeamCone& ahead = cones.part[0];
  EXPECT_TRUE(ahead.reversed);
  EXPECT_NEAR(length(ahead.cone.apex() - Vec3{0, 0, -2.5}), 0, 1e-12);
  EXPECT_NEAR(ahead.cone.dir.z, -1, 1e-12);
  EXPECT_NEAR(ahead.cone.t_max, 2.5, 1e-12);
  EXPECT_GT(ahead.cone.tan_spread, 0);
  // Past it, a cone from the focus onward, to the beam's length.
  const BeamCone& past = cones.part[1];
  EXPECT_FALSE(past.reversed);
  EXPECT_NEAR(past.cone.dir.z, 1, 1e-12);
  EXPECT_NEAR(past.cone.t_max, 7.5, 1e-12);
  EXPECT_EQ(past.cone.tan_spread, ahead.cone.tan_spread);
}

TEST(ConeOptics, SnellAndTheCriticalAngle) {
  Beam in;
  in.point = {0, 0, 0};
  in.width = 1e-3;
  in.rate = 1e-4;
  const double critical = std::asin(1 / 1.5);
  for (double i : {0.0, 20 * kDeg, critical - 1e-9}) {
    in.dir = {std::sin(i), 0, -std::cos(i)};
    const auto out = refract_beam(in, {0, 0, 1}, 0, 1.5, 1);
    ASSERT_TRUE(out.has_value()) << i;
    EXPECT_NEAR(std::hypot(out->dir.x, out->dir.y), std::min(1.0, 1.5 * std::sin(i)), 1e-6);
    EXPECT_TRUE(std::isfinite(out->rate) && std::isfinite(out->width));
  }
  for (double i : {critical + 1e-9, 60 * kDeg, 89.9 * kDeg}) {
    in.dir = {std::sin(i), 0, -std::cos(i)};
    EXPECT_FALSE(refract_beam(in, {0, 0, 1}, 0, 1.5, 1).has_value()) << i;
    EXPECT_EQ(fresnel_dielectric(std::cos(i), 1.5, 1), 1.0);
  }
}

TEST(ConeOptics, ABallLensFocusesAtItsBackFocalDistance) {
  // A glass ball of radius R, index n: effective focal length n R / (2 (n - 1)) from its
  // centre, so its back focus lies that less R beyond the far surface (paraxial).
  const double r = 2, n = 1.5;
  Beam b;
  b.point = {0, 0, r};
  b.dir = {0, 0, -1};
  b.width = 1e-6;
  b.rate = 0;
  auto in = refract_beam(b, {0, 0, 1}, 1 / r, 1, n);
  ASSERT_TRUE(in.has_value());
  // Across the ball to its far side: the width changes by rate per unit distance.
  Beam across = *in;
  across.point = {0, 0, -r};
  across.width = in->width + in->rate * 2 * r;
  auto out = refract_beam(across, {0, 0, -1}, -1 / r, n, 1);
  ASSERT_TRUE(out.has_value());
  ASSERT_LT(out->rate, 0);
  EXPECT_NEAR(out->width / -out->rate, n * r / (2 * (n - 1)) - r, 1e-6);
}

TEST(ConeOptics, FresnelAgainstItsClosedForms) {
  EXPECT_NEAR(fresnel_dielectric(1, 1, 1.5), 0.04, 1e-12);
  EXPECT_NEAR(fresnel_dielectric(1, 1.5, 1), 0.04, 1e-12);
  // At Brewster's angle the p-polarized part vanishes: what is left is half of rs^2.
  const double brewster = std::atan(1.5), ci = std::cos(brewster), ct = std::cos(std::asin(std::sin(brewster) / 1.5));
  const double rs = (ci - 1.5 * ct) / (ci + 1.5 * ct);
  EXPECT_NEAR(fresnel_dielectric(ci, 1, 1.5), 0.5 * rs * rs, 1e-12);
  EXPECT_NEAR(fresnel_dielectric(1e-12, 1, 1.5), 1, 1e-9);  // grazing: all reflected
}

TEST(ConeOptics, ExtremesStayFinite) {
  auto finite = [](const Beam& b) {
    return std::isfinite(b.width) && std::isfinite(b.rate) && std::fabs(b.rate) <= kMaxBeamRate &&
           std::isfinite(b.dir.x) && std::isfinite(b.dir.y) && std::isfinite(b.dir.z);
  };
  Beam b;
  b.point = {0, 0, 1};
  b.width = 1e-3;
  b.rate = 1e-3;
  // Grazing incidence, 1e-7 rad off the tangent plane, on a strongly curved sphere.
  b.dir = normalize(Vec3{1, 0, -1e-7});
  for (double k : {1e-9, 1.0, 1e9, -1e9}) {
    EXPECT_TRUE(finite(reflect_beam(b, {0, 0, 1}, k))) << k;
    const auto r = refract_beam(b, {0, 0, 1}, k, 1, 1.5);
    ASSERT_TRUE(r.has_value());
    EXPECT_TRUE(finite(*r)) << k;
  }
  // Broadened toward pi / 2: held at 80 degrees.
  b.dir = {0, 0, -1};
  EXPECT_EQ(reflect_beam(b, {0, 0, 1}, 0, 1.5).rate, kMaxBeamRate);
  // A beam of no width, and one of no spread.
  Beam point = b;
  point.width = 0;
  EXPECT_TRUE(finite(reflect_beam(point, {0, 0, 1}, 1e6)));
  EXPECT_EQ(beam_cones(point, 10, 1e6).count, 1);
  Beam parallel = b;
  parallel.rate = 0;
  const BeamCones pc = beam_cones(parallel, 10, 1e6);
  ASSERT_EQ(pc.count, 1);
  EXPECT_GT(pc.part[0].cone.tan_spread, 0);
  EXPECT_NEAR(pc.part[0].cone.virtual_offset, 1e6, 1e-3);
  // Between two parallel mirrors, 10,000 bounces: the width grows by rate per unit, finite.
  Beam bounce = b;
  for (int i = 0; i < 10000; ++i) {
    bounce = reflect_beam(bounce, {0, 0, 1}, 0);
    bounce.width += bounce.rate * 1.0;
    ASSERT_TRUE(finite(bounce)) << i;
  }
  EXPECT_NEAR(bounce.width, b.width + 10000 * b.rate, 1e-9);
}

}  // namespace
}  // namespace ct
