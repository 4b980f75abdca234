// Lane types for the mask builders (coverage_mask_kernels.h), after Embree's vfloat<N> and
// vbool<N>: DoubleLanes<N> holds the doubles of N mask samples and LaneMask<N> what a test
// said of each, with the few operations the sample tests use (load, broadcast, +, -, *,
// comparisons, &, ^, and the lanes as mask bits). N = 1 is plain C++ (any target), N = 2
// SSE2 (part of every x86-64), N = 4 AVX2 (only where the including file is compiled for it:
// coverage_mask_avx2.cpp).
//
// Each operation is the one IEEE operation of the scalar expression it stands for, lane by
// lane, and nothing fuses a multiply and an add (neither file is compiled with FMA; -mavx2
// does not imply it), so the sample tests of coverage_detail.h set the same bits at every N.
//
// In an anonymous namespace: each file that includes this gets its own copy of every
// function, compiled for that file's instruction set. With external linkage the linker would
// keep one copy of an inline function that both files emit, and it might be the AVX2 file's.
#pragma once

#include "core/coverage/coverage.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace ct::coverage_detail {
namespace {

template <int N>
struct DoubleLanes;
template <int N>
struct LaneMask;

// Mask bits 0 .. 63 from the 64 / N lane groups, group k holding samples N k .. N k + N - 1.
template <int N>
CoverageMask mask_bits(const LaneMask<N>* groups) {
  CoverageMask m = 0;
  for (int k = 0; k < kMaskSamples / N; ++k) m |= lane_bits(groups[k]) << (N * k);
  return m;
}

// ---- One lane ------------------------------------------------------------------------

template <>
struct LaneMask<1> {
  bool v;
  static LaneMask none() { return {false}; }
};
inline LaneMask<1> operator&(LaneMask<1> a, LaneMask<1> b) { return {a.v && b.v}; }
inline LaneMask<1> operator^(LaneMask<1> a, LaneMask<1> b) { return {a.v != b.v}; }
inline CoverageMask lane_bits(LaneMask<1> a) { return CoverageMask(a.v); }

template <>
struct DoubleLanes<1> {
  static constexpr int kCount = 1;
  double v;
  explicit DoubleLanes(double a) : v(a) {}
  static DoubleLanes load(const double* p) { return DoubleLanes(*p); }
};
using D1 = DoubleLanes<1>;
inline D1 operator+(D1 a, D1 b) { return D1(a.v + b.v); }
inline D1 operator-(D1 a, D1 b) { return D1(a.v - b.v); }
inline D1 operator*(D1 a, D1 b) { return D1(a.v * b.v); }
inline LaneMask<1> operator<=(D1 a, D1 b) { return {a.v <= b.v}; }
inline LaneMask<1> operator>(D1 a, D1 b) { return {a.v > b.v}; }
inline LaneMask<1> operator>=(D1 a, D1 b) { return {a.v >= b.v}; }

// ---- Two lanes: SSE2 ------------------------------------------------------------------

#if defined(__SSE2__)

// Each lane all ones (true) or all zeros, as SSE2's comparisons leave it.
template <>
struct LaneMask<2> {
  __m128d v;
  static LaneMask none() { return {_mm_setzero_pd()}; }
};
inline LaneMask<2> operator&(LaneMask<2> a, LaneMask<2> b) { return {_mm_and_pd(a.v, b.v)}; }
inline LaneMask<2> operator^(LaneMask<2> a, LaneMask<2> b) { return {_mm_xor_pd(a.v, b.v)}; }
inline CoverageMask lane_bits(LaneMask<2> a) { return CoverageMask(static_cast<unsigned>(_mm_movemask_pd(a.v))); }

// All 32 groups 16 lanes at a time: one 32-bit half of each lane (shufps), then signed
// saturation to 16 and to 8 bits, then pmovmskb; fewer instructions than 32 movmskpd.
template <>
inline CoverageMask mask_bits<2>(const LaneMask<2>* groups) {
  auto halves = [](LaneMask<2> a, LaneMask<2> b) {
    return _mm_castps_si128(_mm_shuffle_ps(_mm_castpd_ps(a.v), _mm_castpd_ps(b.v), _MM_SHUFFLE(2, 0, 2, 0)));
  };
  CoverageMask m = 0;
  for (int g = 0; g < kMaskSamples / 2; g += 8) {
    const LaneMask<2>* l = groups + g;
    const __m128i w0 = _mm_packs_epi32(halves(l[0], l[1]), halves(l[2], l[3]));
    const __m128i w1 = _mm_packs_epi32(halves(l[4], l[5]), halves(l[6], l[7]));
    const unsigned bits = static_cast<unsigned>(_mm_movemask_epi8(_mm_packs_epi16(w0, w1)));
    m |= CoverageMask(bits) << (2 * g);
  }
  return m;
}

template <>
struct DoubleLanes<2> {
  static constexpr int kCount = 2;
  __m128d v;
  explicit DoubleLanes(__m128d a) : v(a) {}
  explicit DoubleLanes(double a) : v(_mm_set1_pd(a)) {}
  static DoubleLanes load(const double* p) { return DoubleLanes(_mm_load_pd(p)); }  // 16-byte aligned
};
using D2 = DoubleLanes<2>;
inline D2 operator+(D2 a, D2 b) { return D2(_mm_add_pd(a.v, b.v)); }
inline D2 operator-(D2 a, D2 b) { return D2(_mm_sub_pd(a.v, b.v)); }
inline D2 operator*(D2 a, D2 b) { return D2(_mm_mul_pd(a.v, b.v)); }
inline LaneMask<2> operator<=(D2 a, D2 b) { return {_mm_cmple_pd(a.v, b.v)}; }
inline LaneMask<2> operator>(D2 a, D2 b) { return {_mm_cmpgt_pd(a.v, b.v)}; }
inline LaneMask<2> operator>=(D2 a, D2 b) { return {_mm_cmpge_pd(a.v, b.v)}; }

#endif

// ---- Four lanes: AVX2 -----------------------------------------------------------------

#if defined(__AVX2__)

template <>
struct LaneMask<4> {
  __m256d v;
  static LaneMask none() { return {_mm256_setzero_pd()}; }
};
inline LaneMask<4> operator&(LaneMask<4> a, LaneMask<4> b) { return {_mm256_and_pd(a.v, b.v)}; }
inline LaneMask<4> operator^(LaneMask<4> a, LaneMask<4> b) { return {_mm256_xor_pd(a.v, b.v)}; }
inline CoverageMask lane_bits(LaneMask<4> a) { return CoverageMask(static_cast<unsigned>(_mm256_movemask_pd(a.v))); }

template <>
struct DoubleLanes<4> {
  static constexpr int kCount = 4;
  __m256d v;
  explicit DoubleLanes(__m256d a) : v(a) {}
  explicit DoubleLanes(double a) : v(_mm256_set1_pd(a)) {}
  static DoubleLanes load(const double* p) { return DoubleLanes(_mm256_loadu_pd(p)); }  // 16-byte aligned only
};
using D4 = DoubleLanes<4>;
inline D4 operator+(D4 a, D4 b) { return D4(_mm256_add_pd(a.v, b.v)); }
inline D4 operator-(D4 a, D4 b) { return D4(_mm256_sub_pd(a.v, b.v)); }
inline D4 operator*(D4 a, D4 b) { return D4(_mm256_mul_pd(a.v, b.v)); }
// The ordered predicates: the results of SSE2's cmplepd, cmpgtpd and cmpgepd (quiet or
// signalling differ only in the floating-point flags a NaN raises, which nothing reads).
inline LaneMask<4> operator<=(D4 a, D4 b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_LE_OQ)}; }
inline LaneMask<4> operator>(D4 a, D4 b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ)}; }
inline LaneMask<4> operator>=(D4 a, D4 b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_GE_OQ)}; }

#endif

}  // namespace
}  // namespace ct::coverage_detail
