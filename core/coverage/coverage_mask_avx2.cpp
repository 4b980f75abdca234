#include "core/coverage/coverage_mask_avx2.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define CT_AVX2_MASKS 1
#include <immintrin.h>
#endif

namespace ct::coverage_detail {

#if defined(CT_AVX2_MASKS)

namespace {

constexpr int kQuads = kMaskSamples / 4;  // samples 4k .. 4k + 3 per lane group

// The four lanes (all ones or all zeros) of group k as mask bits 4k .. 4k + 3. Without FMA
// in the target, no multiply and add can be fused, so each lane rounds as SSE2 and the
// scalar code do.
__attribute__((target("avx2"))) inline CoverageMask quad_bits(__m256d lanes, int k) {
  return CoverageMask(static_cast<unsigned>(_mm256_movemask_pd(lanes))) << (4 * k);
}

}  // namespace

bool avx2_masks_available() {
  static const bool available = [] {
    __builtin_cpu_init();  // in case this runs before the runtime's own initialisation
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return available;
}

__attribute__((target("avx2"))) CoverageMask sphere_mask_avx2(const MaskSampleSet& s, const SphereSampleTest& t) {
  const __m256d tx = _mm256_set1_pd(t.tx), ty = _mm256_set1_pd(t.ty), z = _mm256_set1_pd(t.z);
  const __m256d two_z = _mm256_set1_pd(2.0 * t.z), c = _mm256_set1_pd(t.c), tl2 = _mm256_set1_pd(t.tl2);
  const __m256d zero = _mm256_setzero_pd();
  CoverageMask m = 0;
  for (int k = 0; k < kQuads; ++k) {
    const __m256d x = _mm256_loadu_pd(s.x + 4 * k), y = _mm256_loadu_pd(s.y + 4 * k);
    // u = tx x + ty y; (u + z >= 0) & (u (u + 2z) + c - tl2 (x^2 + y^2) >= 0)
    const __m256d u = _mm256_add_pd(_mm256_mul_pd(tx, x), _mm256_mul_pd(ty, y));
    const __m256d q = _mm256_sub_pd(_mm256_add_pd(_mm256_mul_pd(u, _mm256_add_pd(u, two_z)), c),
                                    _mm256_mul_pd(tl2, _mm256_loadu_pd(s.r2 + 4 * k)));
    const __m256d in = _mm256_and_pd(_mm256_cmp_pd(_mm256_add_pd(u, z), zero, _CMP_GE_OQ), _mm256_cmp_pd(q, zero, _CMP_GE_OQ));
    m |= quad_bits(in, k);
  }
  return m;
}

__attribute__((target("avx2"))) CoverageMask plane_mask_avx2(const MaskSampleSet& s, const PlaneView& p, double tan_a) {
  const __m256d mx = _mm256_set1_pd(p.mx), my = _mm256_set1_pd(p.my), mz = _mm256_set1_pd(p.mz);
  const __m256d ta = _mm256_set1_pd(tan_a), zero = _mm256_setzero_pd();
  CoverageMask m = 0;
  for (int k = 0; k < kQuads; ++k) {
    const __m256d x = _mm256_loadu_pd(s.x + 4 * k), y = _mm256_loadu_pd(s.y + 4 * k);
    // tan_a (x mx + y my) + mz > 0
    const __m256d v = _mm256_add_pd(_mm256_mul_pd(ta, _mm256_add_pd(_mm256_mul_pd(x, mx), _mm256_mul_pd(y, my))), mz);
    m |= quad_bits(_mm256_cmp_pd(v, zero, _CMP_GT_OQ), k);
  }
  return m;
}

__attribute__((target("avx2"))) CoverageMask polygon_mask_avx2(const MaskSampleSet& s, const MaskEdge* edges, int count) {
  __m256d parity[kQuads];
  for (int k = 0; k < kQuads; ++k) parity[k] = _mm256_setzero_pd();
  const __m256d zero = _mm256_setzero_pd();
  for (int e = 0; e < count; ++e) {
    const MaskEdge& t = edges[e];
    const __m256d lo_y = _mm256_set1_pd(t.lo_y), hi_y = _mm256_set1_pd(t.hi_y);
    if (t.straddle_only) {
      for (int k = 0; k < kQuads; ++k) {
        const __m256d y = _mm256_loadu_pd(s.y + 4 * k);
        const __m256d straddles = _mm256_and_pd(_mm256_cmp_pd(lo_y, y, _CMP_LE_OQ), _mm256_cmp_pd(hi_y, y, _CMP_GT_OQ));
        parity[k] = _mm256_xor_pd(parity[k], straddles);
      }
      continue;
    }
    const __m256d lo_x = _mm256_set1_pd(t.lo_x), dx = _mm256_set1_pd(t.dx), dy = _mm256_set1_pd(t.dy);
    for (int k = 0; k < kQuads; ++k) {
      const __m256d x = _mm256_loadu_pd(s.x + 4 * k), y = _mm256_loadu_pd(s.y + 4 * k);
      const __m256d straddles = _mm256_and_pd(_mm256_cmp_pd(lo_y, y, _CMP_LE_OQ), _mm256_cmp_pd(hi_y, y, _CMP_GT_OQ));
      // dx (y - lo_y) - dy (x - lo_x) > 0: the sample is left of the upward edge
      const __m256d f = _mm256_sub_pd(_mm256_mul_pd(dx, _mm256_sub_pd(y, lo_y)), _mm256_mul_pd(dy, _mm256_sub_pd(x, lo_x)));
      parity[k] = _mm256_xor_pd(parity[k], _mm256_and_pd(straddles, _mm256_cmp_pd(f, zero, _CMP_GT_OQ)));
    }
  }
  CoverageMask m = 0;
  for (int k = 0; k < kQuads; ++k) m |= quad_bits(parity[k], k);
  return m;
}

#else  // no AVX2 builders on this target: never called

bool avx2_masks_available() { return false; }
CoverageMask sphere_mask_avx2(const MaskSampleSet&, const SphereSampleTest&) { return 0; }
CoverageMask plane_mask_avx2(const MaskSampleSet&, const PlaneView&, double) { return 0; }
CoverageMask polygon_mask_avx2(const MaskSampleSet&, const MaskEdge*, int) { return 0; }

#endif

}  // namespace ct::coverage_detail
