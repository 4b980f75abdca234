// Coverage mask sample positions: 64 directions over the cone's cap, one per cell of equal
// solid angle, on a sunflower (Vogel) spiral: sample i at azimuth i * golden angle and polar
// angle theta_i with 1 - cos(theta_i) = ((i + 0.5) / 64) (1 - cos a).
//
// In normalized tangent coordinates sample i lies at radius tan(theta_i) / tan(a). For thin
// cones that is sqrt((i + 0.5) / 64) (1 + O(a^2)), a fixed table; above a = 1e-4 (where the
// O(a^2) term could reach 1e-8) the radii are recomputed per cone: 64 square roots and
// divisions, no trigonometry (the azimuths are tabled).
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
double wide_radius(const ConeFrame& cone, double u) {
  const double vs = u * cone.versin_a;
  const double sin_t = std::sqrt(vs * (2.0 - vs));
  return sin_t / ((1.0 - vs) * cone.tan_a);
}

}  // namespace

namespace coverage_detail {

void mask_samples(const ConeFrame& cone, TangentPoint out[kMaskSamples]) {
  const SampleTable& t = sample_table();
  const bool thin = cone.half_angle < kThinCone;
  for (int i = 0; i < kMaskSamples; ++i) {
    const double r = thin ? t.r_thin[i] : wide_radius(cone, t.u[i]);
    out[i] = {r * t.cos_phi[i], r * t.sin_phi[i]};
  }
}

}  // namespace coverage_detail

TangentPoint coverage_mask_sample(const ConeFrame& cone, int i) {
  const SampleTable& t = sample_table();
  if (i < 0 || i >= kMaskSamples) return {};
  const double r = cone.half_angle < kThinCone ? t.r_thin[i] : wide_radius(cone, t.u[i]);
  return {r * t.cos_phi[i], r * t.sin_phi[i]};
}

}  // namespace ct
