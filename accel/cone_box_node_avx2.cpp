// cone_may_touch_box (cone_box.h) for four boxes, one per lane of double: a node's four
// children (float boxes, widened exactly) or four primitives' (double) boxes. Each line is the scalar test's
// expression with the same operands in the same order, one IEEE operation per intrinsic (sqrt and division correctly
// rounded as sqrtsd and divsd are; no FMA: this file is built with -mavx2 -ffp-contract=off), and the min/max
// intrinsics are the scalar test's `a > b ? a : b` operand for operand, so each lane's answer
// is the scalar test's. The scalar test returns at its first failed condition; here every
// condition is evaluated and the failures or-ed, the same answer: the slab interval only
// narrows, so t0 > t1 at some axis holds at the last.
//
// Uses no inline function of another header (the linker could keep this file's copy,
// built for AVX2, for the whole program): Vec3 only as data.
#include "accel/cone_box_node_avx2.h"

#if defined(CT_AVX2_CONE_BOX)
#if !defined(__AVX2__) || defined(__FMA__)
#error "cone_box_node_avx2.cpp is compiled with -mavx2 and without FMA where CT_AVX2_CONE_BOX is defined"
#endif
#include <immintrin.h>
#endif

namespace ct {

#if defined(CT_AVX2_CONE_BOX)

namespace {

__m256d widen(const float* four) { return _mm256_cvtps_pd(_mm_loadu_ps(four)); }
__m256d all(double v) { return _mm256_set1_pd(v); }
__m256d add(__m256d a, __m256d b) { return _mm256_add_pd(a, b); }
__m256d sub(__m256d a, __m256d b) { return _mm256_sub_pd(a, b); }
__m256d mul(__m256d a, __m256d b) { return _mm256_mul_pd(a, b); }
// The ordered comparisons: false where either side is NaN, as C++'s < and > are.
__m256d less(__m256d a, __m256d b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
__m256d greater(__m256d a, __m256d b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
__m256d either(__m256d a, __m256d b) { return _mm256_or_pd(a, b); }
unsigned bits(__m256d m) { return static_cast<unsigned>(_mm256_movemask_pd(m)); }

// Bit i set iff the cone may touch the box lo[.][i], hi[.][i] (lane i of each axis).
[[gnu::always_inline]] inline unsigned touched(const ConeBoxQuery& q, const __m256d (&l)[3], const __m256d (&h)[3]) {
  __m256d oc[3], half[3];
  for (int i = 0; i < 3; ++i) {
    oc[i] = sub(mul(add(l[i], h[i]), all(0.5)), all(q.apex[i]));  // centre - apex
    half[i] = mul(sub(h[i], l[i]), all(0.5));
  }
  const __m256d zc = add(add(mul(oc[0], all(q.w[0])), mul(oc[1], all(q.w[1]))), mul(oc[2], all(q.w[2])));
  const __m256d ze = add(add(mul(all(q.abs_w[0]), half[0]), mul(all(q.abs_w[1]), half[1])),
                         mul(all(q.abs_w[2]), half[2]));
  const __m256d oc2 = add(add(mul(oc[0], oc[0]), mul(oc[1], oc[1])), mul(oc[2], oc[2]));
  const __m256d r = _mm256_sqrt_pd(add(add(mul(half[0], half[0]), mul(half[1], half[1])), mul(half[2], half[2])));
  const __m256d slack = mul(all(kCullSlack), add(_mm256_sqrt_pd(oc2), r));
  const __m256d zmax = add(add(zc, ze), slack), zmin = sub(sub(zc, ze), slack);
  __m256d miss = either(either(less(zmax, all(q.z_near)), greater(zmin, all(q.z_far))), less(zmax, all(0.0)));
  if (bits(miss) == 0xF) return 0;

  __m256d s2 = _mm256_setzero_pd();
  for (int i = 0; i < 3; ++i) {
    const __m256d s = sub(oc[i], mul(all(q.w[i]), zc));
    s2 = i == 0 ? mul(s, s) : add(s2, mul(s, s));
  }
  const __m256d sep = _mm256_sqrt_pd(s2);
  const __m256d reach = add(add(mul(zc, all(q.tan_a)), mul(r, all(q.inv_cos_a))), slack);
  miss = either(miss, _mm256_and_pd(greater(oc2, mul(r, r)), greater(sep, reach)));
  if (bits(miss) == 0xF) return 0;

  const __m256d rho = add(mul(mul(zmax, all(q.tan_a)), all(1 + kCullSlack)), slack);
  __m256d t0 = sub(all(q.t_start), slack), t1 = all(q.z_far);
  for (int i = 0; i < 3; ++i) {
    const __m256d o = all(q.apex[i]);
    const __m256d a = sub(l[i], rho), b = add(h[i], rho);
    if (q.w[i] == 0) {
      miss = either(miss, either(less(o, a), greater(o, b)));
      continue;
    }
    const __m256d d = all(q.w[i]);
    const __m256d ta = _mm256_div_pd(sub(a, o), d), tb = _mm256_div_pd(sub(b, o), d);
    // max_pd(x, y) is x > y ? x : y and min_pd(x, y) is x < y ? x : y, operand for operand.
    const __m256d near = _mm256_min_pd(tb, ta), far = _mm256_max_pd(ta, tb);  // the swap
    t0 = _mm256_max_pd(near, t0);
    t1 = _mm256_min_pd(far, t1);
  }
  miss = either(miss, greater(t0, t1));
  return ~bits(miss) & 0xFu;
}

}  // namespace

unsigned cone_children_avx2(const ConeBoxQuery& q, const float (&lo)[3][4], const float (&hi)[3][4]) {
  const __m256d l[3] = {widen(lo[0]), widen(lo[1]), widen(lo[2])};
  const __m256d h[3] = {widen(hi[0]), widen(hi[1]), widen(hi[2])};
  return touched(q, l, h);
}

unsigned cone_prims_avx2(const ConeBoxQuery& q, const Vec3* lo, const Vec3* hi, const uint32_t* prims, int count) {
  // Lanes past `count` repeat the first box; their bits are dropped.
  const uint32_t p0 = prims[0], p1 = prims[count > 1 ? 1 : 0], p2 = prims[count > 2 ? 2 : 0],
                 p3 = prims[count > 3 ? 3 : 0];
  const __m256d l[3] = {_mm256_set_pd(lo[p3].x, lo[p2].x, lo[p1].x, lo[p0].x),
                        _mm256_set_pd(lo[p3].y, lo[p2].y, lo[p1].y, lo[p0].y),
                        _mm256_set_pd(lo[p3].z, lo[p2].z, lo[p1].z, lo[p0].z)};
  const __m256d h[3] = {_mm256_set_pd(hi[p3].x, hi[p2].x, hi[p1].x, hi[p0].x),
                        _mm256_set_pd(hi[p3].y, hi[p2].y, hi[p1].y, hi[p0].y),
                        _mm256_set_pd(hi[p3].z, hi[p2].z, hi[p1].z, hi[p0].z)};
  return touched(q, l, h) & ((1u << count) - 1);
}

#else  // not an x86-64 build: never called (widest_cone_box_lanes() is 1)

unsigned cone_children_avx2(const ConeBoxQuery&, const float (&)[3][4], const float (&)[3][4]) { return 0; }
unsigned cone_prims_avx2(const ConeBoxQuery&, const Vec3*, const Vec3*, const uint32_t*, int) { return 0; }

#endif

}  // namespace ct
