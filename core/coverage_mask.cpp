// Coverage mask sample positions: 64 directions over the cone's cap, one per cell of equal
// solid angle, on a sunflower (Vogel) spiral: sample i at azimuth i * golden angle and polar
// angle theta_i with 1 - cos(theta_i) = ((i + 0.5) / 64) (1 - cos a).
//
// In normalized tangent coordinates sample i lies at radius tan(theta_i) / tan(a). For thin
// cones that is sqrt((i + 0.5) / 64) (1 + O(a^2)), a fixed table; above a = 1e-4 (where the
// O(a^2) term could reach 1e-8) the radii are recomputed per cone, by a short series up to
// a = 0.2 and directly above; no trigonometry (the azimuths are tabled).
#include <cmath>

#include "core/coverage_detail.h"

namespace ct {

using namespace coverage_detail;

namespace {

constexpr double kThinCone = 1e-4;

struct SampleTable {
  double cos_phi[kMaskSamples], sin_phi[kMaskSamples];
  double u[kMaskSamples];       // (i + 0.5) / 64: the sample's share of the cap's versine
  double r_thin[kMaskSamples];  // sqrt(u)
  SampleTable() {
    const double golden = kPi * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < kMaskSamples; ++i) {
      const double phi = golden * i;
      cos_phi[i] = std::cos(phi), sin_phi[i] = std::sin(phi);
      u[i] = (i + 0.5) / kMaskSamples;
      r_thin[i] = std::sqrt(u[i]);
    }
  }
};

const SampleTable& sample_table() {
  static const SampleTable table;
  return table;
}

// tan(theta_i) / tan(a) from versin(theta_i) = u_i versin(a): exact at every spread.
double wide_radius(double versin_a, double inv_tan_a, double u) {
  const double vs = u * versin_a;
  return std::sqrt(vs * (2.0 - vs)) / (1.0 - vs) * inv_tan_a;
}

// Below a = 0.2 (versin < 0.02) the same as sqrt(u) sqrt(2 versin_a) / tan(a) g(u versin_a)
// with g(x) = sqrt(1 - x/2) / (1 - x) = 1 + 3/4 x + 23/32 x^2 + 91/128 x^3 + 1451/2048 x^4
// + 5797/8192 x^5 + O(0.71 x^6): relative error < 5e-11, and no square root or division per
// sample (a mask costs 64 of them otherwise). Below versin 1e-4 (a < 0.014, primary cones)
// the quadratic suffices (error < 0.71 x^3 < 1e-12).
constexpr double kModerateVersin = 0.02, kSmallVersin = 1e-4;

template <int kDegree>
void moderate_radii(const SampleTable& t, double scale, double versin_a, TangentPoint out[kMaskSamples]) {
  for (int i = 0; i < kMaskSamples; ++i) {
    const double x = t.u[i] * versin_a;
    double g;
    if constexpr (kDegree == 2) {
      g = 1.0 + x * (0.75 + x * (23.0 / 32));
    } else {
      g = 1.0 + x * (0.75 + x * (23.0 / 32 + x * (91.0 / 128 + x * (1451.0 / 2048 + x * (5797.0 / 8192)))));
    }
    const double r = scale * t.r_thin[i] * g;
    out[i] = {r * t.cos_phi[i], r * t.sin_phi[i]};
  }
}

}  // namespace

namespace coverage_detail {

void mask_samples(const ConeFrame& cone, TangentPoint out[kMaskSamples]) {
  const SampleTable& t = sample_table();
  if (cone.half_angle < kThinCone) {
    for (int i = 0; i < kMaskSamples; ++i) out[i] = {t.r_thin[i] * t.cos_phi[i], t.r_thin[i] * t.sin_phi[i]};
    return;
  }
  const double versin_a = cone.versin_a, inv_tan_a = 1.0 / cone.tan_a;
  if (versin_a < kModerateVersin) {
    const double scale = std::sqrt(2.0 * versin_a) * inv_tan_a;
    if (versin_a < kSmallVersin) {
      moderate_radii<2>(t, scale, versin_a, out);
    } else {
      moderate_radii<5>(t, scale, versin_a, out);
    }
    return;
  }
  for (int i = 0; i < kMaskSamples; ++i) {
    const double r = wide_radius(versin_a, inv_tan_a, t.u[i]);
    out[i] = {r * t.cos_phi[i], r * t.sin_phi[i]};
  }
}

}  // namespace coverage_detail

TangentPoint coverage_mask_sample(const ConeFrame& cone, int i) {
  if (i < 0 || i >= kMaskSamples) return {};
  // The same arithmetic as mask_samples, so that the published positions are the tested ones.
  TangentPoint all[kMaskSamples];
  mask_samples(cone, all);
  return all[i];
}

}  // namespace ct
