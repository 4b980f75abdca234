// A pixel's deep samples from how it was made (PixelTrace): one per hit-list entry the
// pixel sees (visible weight > 0), front to back, at the entry's depth.
//
// The visible weights w_i (composite_weights) add up: the pixel's colour is the sum of
// w_i * colour_i plus the background times 1 - sum w_i. Deep compositors (OpenEXR's
// CompositeDeepScanLine, OIIO's flatten, Nuke) merge samples by "over" instead, each
// sample's alpha the fraction of what lies behind it that it hides. So a sample's alpha is
// a_i = w_i / (1 - w_0 - ... - w_{i-1}), its colour colour_i * a_i: over then gives
// colour_i * w_i per sample (the product of the 1 - a_j before it is 1 - the sum of w_j)
// and the pixel's alpha, sum w_i.
#pragma once

#include <cstdint>

#include "core/deep_image.h"
#include "shading/render_result.h"

namespace ct {

// Writes the pixel's samples into out[0, trace.hits.size()) and returns how many.
uint32_t deep_samples_of(const PixelTrace& trace, DeepSample* out);

}  // namespace ct
