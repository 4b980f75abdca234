// Coverage mask sample positions: 64 directions over the cone's cap, one per cell of equal
// solid angle, on a sunflower (Vogel) spiral: sample i at azimuth i * golden angle and polar
// angle theta_i with 1 - cos(theta_i) = ((i + 0.5) / 64) (1 - cos a).
//
// In normalized tangent coordinates sample i lies at radius tan(theta_i) / tan(a). For thin
// cones that is sqrt((i + 0.5) / 64) (1 + O(a^2)), a fixed table; above a = 1e-4 (where the
// O(a^2) term could reach 1e-8) the radii are recomputed per spread, by a short series up to
// a = 0.2 and directly above; no trigonometry (the azimuths are tabled). A per-thread cache of
// the last few spreads makes that once per spread rather than once per mask.
//
// The mask builders test two samples per instruction (SSE2, part of every x86-64; other
// targets take the scalar loop), or four where the CPU has AVX2 (coverage_mask_avx2.cpp),
// with exactly the arithmetic of the per-sample tests in
// coverage_detail.h, so the bits are the same either way. Intrinsics rather than loops left
// to the vectorizer: GCC 12 at -O3 does not vectorize these loops for plain x86-64 (under
// the default -ftrapping-math it will not if-convert the comparisons; with vector-extension
// types it normalizes each comparison's lanes through integer registers).
#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>

#include "core/coverage/coverage_detail.h"
#include "core/coverage/coverage_mask_avx2.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace ct {

using namespace coverage_detail;

namespace {

constexpr double kThinCone = 1e-4;

struct SampleTable {
  alignas(16) double cos_phi[kMaskSamples];
  alignas(16) double sin_phi[kMaskSamples];
  alignas(16) double u[kMaskSamples];       // (i + 0.5) / 64: the sample's share of the cap's versine
  alignas(16) double r_thin[kMaskSamples];  // sqrt(u)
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

#if defined(__SSE2__)

// Two samples at a time, with exactly the scalar arithmetic below (sqrtpd and divpd round as
// sqrtsd and divsd do), the squared radii and the bounding box in the same pass.
template <class Radius>
void store_samples(const SampleTable& t, Radius radius, MaskSampleSet& out) {
  __m128d x_min = _mm_set1_pd(INFINITY), x_max = _mm_set1_pd(-INFINITY), y_min = x_min, y_max = x_max;
  for (int i = 0; i < kMaskSamples; i += 2) {
    const __m128d r = radius(i);
    const __m128d x = _mm_mul_pd(r, _mm_load_pd(t.cos_phi + i)), y = _mm_mul_pd(r, _mm_load_pd(t.sin_phi + i));
    _mm_store_pd(out.x + i, x), _mm_store_pd(out.y + i, y);
    _mm_store_pd(out.r2 + i, _mm_add_pd(_mm_mul_pd(x, x), _mm_mul_pd(y, y)));
    x_min = _mm_min_pd(x_min, x), x_max = _mm_max_pd(x_max, x);
    y_min = _mm_min_pd(y_min, y), y_max = _mm_max_pd(y_max, y);
  }
  double lo[2], hi[2];
  _mm_storeu_pd(lo, x_min), _mm_storeu_pd(hi, x_max);
  out.x_min = std::min(lo[0], lo[1]), out.x_max = std::max(hi[0], hi[1]);
  _mm_storeu_pd(lo, y_min), _mm_storeu_pd(hi, y_max);
  out.y_min = std::min(lo[0], lo[1]), out.y_max = std::max(hi[0], hi[1]);
}

template <int kDegree>
void moderate_radii(const SampleTable& t, double scale, double versin_a, MaskSampleSet& out) {
  const __m128d v = _mm_set1_pd(versin_a), sc = _mm_set1_pd(scale), one = _mm_set1_pd(1.0);
  auto c = [](double k) { return _mm_set1_pd(k); };
  store_samples(t, [&](int i) {
    const __m128d x = _mm_mul_pd(_mm_load_pd(t.u + i), v);
    __m128d g;
    if constexpr (kDegree == 2) {
      g = _mm_add_pd(c(0.75), _mm_mul_pd(x, c(23.0 / 32)));
    } else {
      g = _mm_add_pd(c(1451.0 / 2048), _mm_mul_pd(x, c(5797.0 / 8192)));
      g = _mm_add_pd(c(91.0 / 128), _mm_mul_pd(x, g));
      g = _mm_add_pd(c(23.0 / 32), _mm_mul_pd(x, g));
      g = _mm_add_pd(c(0.75), _mm_mul_pd(x, g));
    }
    g = _mm_add_pd(one, _mm_mul_pd(x, g));
    return _mm_mul_pd(_mm_mul_pd(sc, _mm_load_pd(t.r_thin + i)), g);
  }, out);
}

void wide_radii(const SampleTable& t, double versin_a, double inv_tan_a, MaskSampleSet& out) {
  const __m128d v = _mm_set1_pd(versin_a), it = _mm_set1_pd(inv_tan_a), one = _mm_set1_pd(1.0), two = _mm_set1_pd(2.0);
  store_samples(t, [&](int i) {
    const __m128d vs = _mm_mul_pd(_mm_load_pd(t.u + i), v);
    return _mm_mul_pd(_mm_div_pd(_mm_sqrt_pd(_mm_mul_pd(vs, _mm_sub_pd(two, vs))), _mm_sub_pd(one, vs)), it);
  }, out);
}

#endif

// The reference arithmetic (and the path for targets without SSE2).
template <int kDegree>
void moderate_radii_scalar(const SampleTable& t, double scale, double versin_a, MaskSampleSet& out) {
  for (int i = 0; i < kMaskSamples; ++i) {
    const double x = t.u[i] * versin_a;
    double g;
    if constexpr (kDegree == 2) {
      g = 1.0 + x * (0.75 + x * (23.0 / 32));
    } else {
      g = 1.0 + x * (0.75 + x * (23.0 / 32 + x * (91.0 / 128 + x * (1451.0 / 2048 + x * (5797.0 / 8192)))));
    }
    const double r = scale * t.r_thin[i] * g;
    out.x[i] = r * t.cos_phi[i], out.y[i] = r * t.sin_phi[i];
  }
}

// The squared radii and the bounding box.
void set_bounds(MaskSampleSet& s) {
  s.x_min = s.x_max = s.x[0], s.y_min = s.y_max = s.y[0];
  for (int i = 0; i < kMaskSamples; ++i) {
    s.r2[i] = s.x[i] * s.x[i] + s.y[i] * s.y[i];
    s.x_min = std::min(s.x_min, s.x[i]), s.x_max = std::max(s.x_max, s.x[i]);
    s.y_min = std::min(s.y_min, s.y[i]), s.y_max = std::max(s.y_max, s.y[i]);
  }
}

void compute_samples_scalar(const ConeFrame& cone, MaskSampleSet& out) {
  const SampleTable& t = sample_table();
  const double versin_a = cone.versin_a, inv_tan_a = 1.0 / cone.tan_a;
  if (versin_a < kModerateVersin) {
    const double scale = std::sqrt(2.0 * versin_a) * inv_tan_a;
    if (versin_a < kSmallVersin) {
      moderate_radii_scalar<2>(t, scale, versin_a, out);
    } else {
      moderate_radii_scalar<5>(t, scale, versin_a, out);
    }
  } else {
    for (int i = 0; i < kMaskSamples; ++i) {
      const double r = wide_radius(versin_a, inv_tan_a, t.u[i]);
      out.x[i] = r * t.cos_phi[i], out.y[i] = r * t.sin_phi[i];
    }
  }
  set_bounds(out);
}

void compute_samples(const ConeFrame& cone, MaskSampleSet& out) {
#if defined(__SSE2__)
  const SampleTable& t = sample_table();
  const double versin_a = cone.versin_a, inv_tan_a = 1.0 / cone.tan_a;
  if (versin_a < kModerateVersin) {
    const double scale = std::sqrt(2.0 * versin_a) * inv_tan_a;
    if (versin_a < kSmallVersin) {
      moderate_radii<2>(t, scale, versin_a, out);
    } else {
      moderate_radii<5>(t, scale, versin_a, out);
    }
  } else {
    wide_radii(t, versin_a, inv_tan_a, out);
  }
#else
  compute_samples_scalar(cone, out);
#endif
}

struct ThinSet {
  MaskSampleSet set;
  ThinSet() {
    const SampleTable& t = sample_table();
    for (int i = 0; i < kMaskSamples; ++i) set.x[i] = t.r_thin[i] * t.cos_phi[i], set.y[i] = t.r_thin[i] * t.sin_phi[i];
    set_bounds(set);
  }
};

// Trivially constructible, so the thread_local needs no guard or constructor call: entries
// start zeroed, and a zero key never matches (lookups have half_angle >= 1e-4). Least
// recently used replacement, so that a spread asked for often (the primary cones') survives
// a stream of others (shadow or reflection cones, each with its own).
struct SampleCache {
  struct Entry {
    uint64_t half_angle, tan_a, versin_a;
    uint64_t used;  // the clock at the last lookup that returned it
    MaskSampleSet set;
  };
  Entry entries[kMaskSampleCacheEntries];
  uint64_t clock;
  unsigned last;  // the entry returned last (looked at first)
};
thread_local SampleCache t_sample_cache;

}  // namespace

namespace coverage_detail {

const MaskSampleSet& mask_sample_set(const ConeFrame& cone) {
  if (cone.half_angle < kThinCone) {
    static const ThinSet thin;
    return thin.set;
  }
  const uint64_t h = std::bit_cast<uint64_t>(cone.half_angle), t = std::bit_cast<uint64_t>(cone.tan_a),
                 v = std::bit_cast<uint64_t>(cone.versin_a);
  SampleCache& cache = t_sample_cache;
  const uint64_t now = ++cache.clock;
  {
    SampleCache::Entry& e = cache.entries[cache.last];
    if (e.half_angle == h && e.tan_a == t && e.versin_a == v) {
      e.used = now;
      return e.set;
    }
  }
  unsigned oldest = 0;
  for (unsigned k = 0; k < kMaskSampleCacheEntries; ++k) {
    SampleCache::Entry& e = cache.entries[k];
    if (e.half_angle == h && e.tan_a == t && e.versin_a == v) {
      e.used = now, cache.last = k;
      return e.set;
    }
    if (e.used < cache.entries[oldest].used) oldest = k;
  }
  SampleCache::Entry& e = cache.entries[oldest];
  compute_samples(cone, e.set);
  e.half_angle = h, e.tan_a = t, e.versin_a = v, e.used = now;
  cache.last = oldest;
  return e.set;
}

void mask_sample_set_reference(const ConeFrame& cone, MaskSampleSet& out) {
  if (cone.half_angle < kThinCone) {
    out = mask_sample_set(cone);
    return;
  }
  compute_samples_scalar(cone, out);
}

void mask_samples(const ConeFrame& cone, TangentPoint out[kMaskSamples]) {
  const MaskSampleSet& s = mask_sample_set(cone);
  for (int i = 0; i < kMaskSamples; ++i) out[i] = {s.x[i], s.y[i]};
}

namespace {

std::atomic<bool>& avx2_switch() {
  static std::atomic<bool> on{avx2_masks_available()};
  return on;
}

bool avx2_on() { return avx2_switch().load(std::memory_order_relaxed); }

}  // namespace

bool use_avx2_masks(bool enable) {
  avx2_switch().store(enable && avx2_masks_available());
  return avx2_on();
}

#if defined(__SSE2__)

namespace {

using D2 = __m128d;  // samples 2k and 2k + 1
constexpr int kPairs = kMaskSamples / 2;

inline CoverageMask pair_bits(D2 lanes, int k) {
  return CoverageMask(static_cast<unsigned>(_mm_movemask_pd(lanes))) << (2 * k);
}

// The 64 lanes (each all ones or all zeros) to bits, 16 at a time: one 32-bit half of each
// lane (shufps), then signed saturation to 16 and to 8 bits, then pmovmskb.
inline CoverageMask pack_lanes(const D2 lanes[kPairs]) {
  CoverageMask m = 0;
  for (int g = 0; g < kPairs; g += 8) {
    const D2* l = lanes + g;
    auto halves = [](D2 a, D2 b) {
      return _mm_castps_si128(_mm_shuffle_ps(_mm_castpd_ps(a), _mm_castpd_ps(b), _MM_SHUFFLE(2, 0, 2, 0)));
    };
    const __m128i w0 = _mm_packs_epi32(halves(l[0], l[1]), halves(l[2], l[3]));
    const __m128i w1 = _mm_packs_epi32(halves(l[4], l[5]), halves(l[6], l[7]));
    const unsigned bits = static_cast<unsigned>(_mm_movemask_epi8(_mm_packs_epi16(w0, w1)));
    m |= CoverageMask(bits) << (2 * g);
  }
  return m;
}

}  // namespace

CoverageMask sphere_mask(const ConeFrame& cone, const SphereSampleTest& t) {
  const MaskSampleSet& s = mask_sample_set(cone);
  if (avx2_on()) return sphere_mask_avx2(s, t);
  const D2 tx = _mm_set1_pd(t.tx), ty = _mm_set1_pd(t.ty), z = _mm_set1_pd(t.z), two_z = _mm_set1_pd(2.0 * t.z);
  const D2 c = _mm_set1_pd(t.c), tl2 = _mm_set1_pd(t.tl2), zero = _mm_setzero_pd();
  CoverageMask m = 0;
  for (int k = 0; k < kPairs; ++k) {
    const D2 x = _mm_load_pd(s.x + 2 * k), y = _mm_load_pd(s.y + 2 * k);
    // u = tx x + ty y; (u + z >= 0) & (u (u + 2z) + c - tl2 (x^2 + y^2) >= 0)
    const D2 u = _mm_add_pd(_mm_mul_pd(tx, x), _mm_mul_pd(ty, y));
    const D2 q = _mm_sub_pd(_mm_add_pd(_mm_mul_pd(u, _mm_add_pd(u, two_z)), c), _mm_mul_pd(tl2, _mm_load_pd(s.r2 + 2 * k)));
    m |= pair_bits(_mm_and_pd(_mm_cmpge_pd(_mm_add_pd(u, z), zero), _mm_cmpge_pd(q, zero)), k);
  }
  return m;
}

CoverageMask plane_mask(const ConeFrame& cone, const PlaneView& p) {
  const MaskSampleSet& s = mask_sample_set(cone);
  if (avx2_on()) return plane_mask_avx2(s, p, cone.tan_a);
  const D2 mx = _mm_set1_pd(p.mx), my = _mm_set1_pd(p.my), mz = _mm_set1_pd(p.mz);
  const D2 tan_a = _mm_set1_pd(cone.tan_a), zero = _mm_setzero_pd();
  CoverageMask m = 0;
  for (int k = 0; k < kPairs; ++k) {
    const D2 x = _mm_load_pd(s.x + 2 * k), y = _mm_load_pd(s.y + 2 * k);
    // tan_a (x mx + y my) + mz > 0
    const D2 v = _mm_add_pd(_mm_mul_pd(tan_a, _mm_add_pd(_mm_mul_pd(x, mx), _mm_mul_pd(y, my))), mz);
    m |= pair_bits(_mm_cmpgt_pd(v, zero), k);
  }
  return m;
}

#else  // scalar fallback: the per-sample tests themselves

CoverageMask sphere_mask(const ConeFrame& cone, const SphereSampleTest& t) { return build_mask(cone, t); }

CoverageMask plane_mask(const ConeFrame& cone, const PlaneView& p) {
  return build_mask(cone, [&](TangentPoint q) { return plane_contains(cone, p, q); });
}

#endif

// Even-odd over the edges of the projected polygon, edge by edge over all 64 samples (two
// edges per pass: the parities are loaded and stored once per pair of edges), the parities
// kept per sample. Each edge is the canonical one of PolygonSampleTest (lower y first) and
// its straddle and side tests are evaluated exactly as there, so the bits are the same and
// two polygons sharing an edge still classify every sample alike.
//
// Shortcuts, each exact: an edge whose y range misses the samples' never straddles one; an
// edge lying wholly left of the samples (x_hi < x_min - margin) is never to their right; one
// wholly right of them (x_lo > x_max + margin) is to the right of every sample it straddles,
// so only its straddle test is evaluated. The margin covers the side test's rounding: for a
// straddling sample, f = dx (y - lo_y) - dy (x - lo_x) = dy (x_edge(y) - x), and the computed
// f is within 2.0001 u (|dx| |y - lo_y| + |dy| |x - lo_x|) <= 2.0001 u dy (|dx| + 1 + |lo_x|)
// of it (|y - lo_y| <= dy, |x| < 1), far below dy * 1e-12 (1 + |lo_x| + |dx|). A triangle
// partly over the cone has one or two edges crossing the samples and the others beyond them.
namespace {

using EdgeTest = MaskEdge;

// Classifies the polygon's edges; returns how many need testing (at most n, into `out`).
int mask_edges(const MaskSampleSet& s, const ProjectedPolygon& poly, EdgeTest* out) {
  const int n = poly.size();
  int m = 0;
  for (int i = 0, j = n - 1; i < n; j = i++) {
    UpwardEdge e;
    if (!upward_edge(poly[j], poly[i], &e)) continue;
    const double lo_x = e.lo_x, lo_y = e.lo_y, hi_y = e.hi_y, dx = e.dx, dy = e.dy;
    if (!(hi_y > s.y_min && lo_y <= s.y_max)) continue;
    const double end_x = lo_x + dx;
    const double x_lo = std::min(lo_x, end_x), x_hi = std::max(lo_x, end_x);
    const double margin = 1e-12 * (1.0 + std::fabs(lo_x) + std::fabs(dx));
    if (x_hi < s.x_min - margin) continue;
    out[m++] = {lo_x, lo_y, hi_y, dx, dy, x_lo > s.x_max + margin};
  }
  return m;
}

#if defined(__SSE2__)

// One edge's crossings of the rays from two samples towards +x, as lanes.
struct FullTest {
  D2 lo_x, lo_y, hi_y, dx, dy;
  explicit FullTest(const EdgeTest& e)
      : lo_x(_mm_set1_pd(e.lo_x)), lo_y(_mm_set1_pd(e.lo_y)), hi_y(_mm_set1_pd(e.hi_y)), dx(_mm_set1_pd(e.dx)),
        dy(_mm_set1_pd(e.dy)) {}
  D2 operator()(D2 x, D2 y) const {
    const D2 straddles = _mm_and_pd(_mm_cmple_pd(lo_y, y), _mm_cmpgt_pd(hi_y, y));
    const D2 f = _mm_sub_pd(_mm_mul_pd(dx, _mm_sub_pd(y, lo_y)), _mm_mul_pd(dy, _mm_sub_pd(x, lo_x)));
    return _mm_and_pd(straddles, _mm_cmpgt_pd(f, _mm_setzero_pd()));
  }
};
struct StraddleTest {
  D2 lo_y, hi_y;
  explicit StraddleTest(const EdgeTest& e) : lo_y(_mm_set1_pd(e.lo_y)), hi_y(_mm_set1_pd(e.hi_y)) {}
  D2 operator()(D2, D2 y) const { return _mm_and_pd(_mm_cmple_pd(lo_y, y), _mm_cmpgt_pd(hi_y, y)); }
};
struct NoTest {
  D2 operator()(D2, D2) const { return _mm_setzero_pd(); }
};

// parity ^= a ^ b over the 32 pairs (parity = a ^ b when `first`).
template <class A, class B>
void apply_edges(const MaskSampleSet& s, D2* parity, bool first, const A& a, const B& b) {
  if (first) {
    for (int k = 0; k < kPairs; ++k) {
      const D2 x = _mm_load_pd(s.x + 2 * k), y = _mm_load_pd(s.y + 2 * k);
      parity[k] = _mm_xor_pd(a(x, y), b(x, y));
    }
  } else {
    for (int k = 0; k < kPairs; ++k) {
      const D2 x = _mm_load_pd(s.x + 2 * k), y = _mm_load_pd(s.y + 2 * k);
      parity[k] = _mm_xor_pd(parity[k], _mm_xor_pd(a(x, y), b(x, y)));
    }
  }
}

template <class A>
void apply_edge_pair(const MaskSampleSet& s, D2* parity, bool first, const A& a, const EdgeTest* b) {
  if (b == nullptr) return apply_edges(s, parity, first, a, NoTest{});
  if (b->straddle_only) return apply_edges(s, parity, first, a, StraddleTest(*b));
  apply_edges(s, parity, first, a, FullTest(*b));
}

#endif

}  // namespace

CoverageMask polygon_mask(const ConeFrame& cone, const ProjectedPolygon& poly) {
  const MaskSampleSet& s = mask_sample_set(cone);
  constexpr int kInlineEdges = 24;
  EdgeTest inline_edges[kInlineEdges];
  std::vector<EdgeTest> heap_edges;
  EdgeTest* edges = inline_edges;
  if (poly.size() > kInlineEdges) {
    heap_edges.resize(poly.size());
    edges = heap_edges.data();
  }
  const int m = mask_edges(s, poly, edges);
  if (m == 0) return 0;
  if (avx2_on()) return polygon_mask_avx2(s, edges, m);
#if defined(__SSE2__)
  D2 parity[kPairs];
  for (int e = 0; e < m; e += 2) {
    const EdgeTest* second = e + 1 < m ? &edges[e + 1] : nullptr;
    if (edges[e].straddle_only) {
      apply_edge_pair(s, parity, e == 0, StraddleTest(edges[e]), second);
    } else {
      apply_edge_pair(s, parity, e == 0, FullTest(edges[e]), second);
    }
  }
  return pack_lanes(parity);
#else
  CoverageMask parity = 0;
  for (int e = 0; e < m; ++e) {
    const EdgeTest& t = edges[e];
    for (int k = 0; k < kMaskSamples; ++k) {
      const double x = s.x[k], y = s.y[k];
      const bool straddles = (t.lo_y <= y) & (t.hi_y > y);
      const bool left = t.straddle_only || t.dx * (y - t.lo_y) - t.dy * (x - t.lo_x) > 0;
      parity ^= CoverageMask(straddles & left) << k;
    }
  }
  return parity;
#endif
}

}  // namespace coverage_detail

TangentPoint coverage_mask_sample(const ConeFrame& cone, int i) {
  if (i < 0 || i >= kMaskSamples) return {};
  // The positions the masks test.
  const MaskSampleSet& s = mask_sample_set(cone);
  return {s.x[i], s.y[i]};
}

}  // namespace ct
