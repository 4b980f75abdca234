#include "shading/deep_samples.h"

#include <algorithm>

namespace ct {

uint32_t deep_samples_of(const PixelTrace& trace, DeepSample* out) {
  uint32_t n = 0;
  double seen = 0;  // visible weight of the samples in front
  for (size_t i = 0; i < trace.hits.size(); ++i) {
    const double w = trace.weights[i];
    if (w <= 0) continue;
    const double behind = 1.0 - seen;
    // Rounding can leave the weights' sum a hair over 1: such a sample hides all behind.
    const double a = behind > w ? w / behind : 1.0;
    const Vec3 c = trace.colors[i] * a;
    const float z = static_cast<float>(trace.hits[i].depth);
    out[n++] = {
        static_cast<float>(c.x), static_cast<float>(c.y), static_cast<float>(c.z), static_cast<float>(a), z, z};
    seen += w;
  }
  return n;
}

}  // namespace ct
