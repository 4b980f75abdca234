#include "core/coverage/coverage_mask_avx2.h"

#if defined(CT_AVX2_MASKS)
#if !defined(__AVX2__)
#error "coverage_mask_avx2.cpp is compiled with -mavx2 where CT_AVX2_MASKS is defined (core/coverage/CMakeLists.txt)"
#endif
#include "core/coverage/coverage_mask_kernels.h"
#endif

namespace ct::coverage_detail {

#if defined(CT_AVX2_MASKS)

CoverageMask sphere_mask_avx2(const MaskSampleSet& s, const SphereSampleTest& t) {
  return sphere_mask_lanes<4>(s, t);
}

CoverageMask plane_mask_avx2(const MaskSampleSet& s, const PlaneView& p, double tan_a) {
  return plane_mask_lanes<4>(s, p, tan_a);
}

CoverageMask polygon_mask_avx2(const MaskSampleSet& s, const MaskEdge* edges, int count) {
  return polygon_mask_lanes<4>(s, edges, count);
}

#else  // not an x86-64 build: never called (widest_mask_lanes() is not 4)

CoverageMask sphere_mask_avx2(const MaskSampleSet&, const SphereSampleTest&) { return 0; }
CoverageMask plane_mask_avx2(const MaskSampleSet&, const PlaneView&, double) { return 0; }
CoverageMask polygon_mask_avx2(const MaskSampleSet&, const MaskEdge*, int) { return 0; }

#endif

}  // namespace ct::coverage_detail
