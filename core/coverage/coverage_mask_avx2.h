// The mask builders four samples per instruction (AVX2), for CPUs that have it: the same
// double arithmetic as the two-lane (SSE2) builders in coverage_mask.cpp and the per-sample
// tests in coverage_detail.h, so the bits are the same on every path. Compiled with
// per-function target attributes (no -mavx2 for the file), so no AVX2 instruction can leak
// into code that runs on other CPUs; coverage_mask.cpp calls these only after asking the CPU.
#pragma once

#include "core/coverage/coverage_detail.h"

namespace ct::coverage_detail {

// One polygon edge as the mask builders test it (see coverage_mask.cpp).
struct MaskEdge {
  double lo_x, lo_y, hi_y, dx, dy;
  bool straddle_only;
};

// Whether this build has the four-lane builders and this CPU runs them.
bool avx2_masks_available();

CoverageMask sphere_mask_avx2(const MaskSampleSet& s, const SphereSampleTest& t);
CoverageMask plane_mask_avx2(const MaskSampleSet& s, const PlaneView& p, double tan_a);
// Even-odd parity over `count` edges (count >= 1).
CoverageMask polygon_mask_avx2(const MaskSampleSet& s, const MaskEdge* edges, int count);

}  // namespace ct::coverage_detail
