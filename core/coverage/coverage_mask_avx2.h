// The mask builders four samples per instruction (AVX2): coverage_mask_kernels.h at N = 4,
// in a file of their own compiled with -mavx2 (core/coverage/CMakeLists.txt, on x86-64;
// elsewhere they are stubs). Nothing else is built for AVX2, and coverage_mask.cpp calls
// these only after asking the CPU.
#pragma once

#include "core/coverage/coverage_detail.h"

namespace ct::coverage_detail {

CoverageMask sphere_mask_avx2(const MaskSampleSet& s, const SphereSampleTest& t);
CoverageMask plane_mask_avx2(const MaskSampleSet& s, const PlaneView& p, double tan_a);
// Even-odd parity over `count` edges (count >= 1).
CoverageMask polygon_mask_avx2(const MaskSampleSet& s, const MaskEdge* edges, int count);

}  // namespace ct::coverage_detail
