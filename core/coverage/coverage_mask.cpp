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
// The mask builders (coverage_mask_kernels.h) test two samples per instruction (SSE2, part
// of every x86-64; other targets one at a time), or four where the CPU has AVX2
// (coverage_mask_avx2.cpp), with the per-sample tests of coverage_detail.h, so the bits are
// the same on every path; this file picks the path. Lane types rather than loops left to the
// vectorizer: GCC 12 at -O3 does not vectorize these loops for plain x86-64 (under the
// default -ftrapping-math it will not if-convert the comparisons; with vector-extension
// types it normalizes each comparison's lanes through integer registers).
#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "core/coverage/coverage_detail.h"
#include "core/coverage/coverage_mask_avx2.h"
#include "core/coverage/coverage_mask_kernels.h"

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
  store_samples(
      t,
      [&](int i) {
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
      },
      out);
}

void wide_radii(const SampleTable& t, double versin_a, double inv_tan_a, MaskSampleSet& out) {
  const __m128d v = _mm_set1_pd(versin_a), it = _mm_set1_pd(inv_tan_a), one = _mm_set1_pd(1.0),
                two = _mm_set1_pd(2.0);
  store_samples(
      t,
      [&](int i) {
    const __m128d vs = _mm_mul_pd(_mm_load_pd(t.u + i), v);
    return _mm_mul_pd(_mm_div_pd(_mm_sqrt_pd(_mm_mul_pd(vs, _mm_sub_pd(two, vs))), _mm_sub_pd(one, vs)), it);
      },
      out);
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
    for (int i = 0; i < kMaskSamples; ++i)
      set.x[i] = t.r_thin[i] * t.cos_phi[i], set.y[i] = t.r_thin[i] * t.sin_phi[i];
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

// The widest lanes this build and this CPU have.
int widest_lanes() {
#if defined(CT_AVX2_MASKS)
  __builtin_cpu_init();  // in case this runs before the runtime's own initialisation
  if (__builtin_cpu_supports("avx2")) return 4;
#endif
#if defined(__SSE2__)
  return 2;
#else
  return 1;
#endif
}

std::atomic<int>& lanes_switch() {
  static std::atomic<int> lanes{widest_mask_lanes()};
  return lanes;
}

// Calls avx2() or lanes(std::integral_constant<int, N>) for the lane count in use.
template <class Lanes, class Avx2>
CoverageMask with_mask_lanes(const Lanes& lanes, const Avx2& avx2) {
  const int n = lanes_switch().load(std::memory_order_relaxed);
  if (n == 4) return avx2();
#if defined(__SSE2__)
  if (n == 2) return lanes(std::integral_constant<int, 2>{});
#endif
  return lanes(std::integral_constant<int, 1>{});
}

}  // namespace

int widest_mask_lanes() {
  static const int widest = widest_lanes();
  return widest;
}

bool use_mask_lanes(int lanes) {
  const bool available = (lanes == 1 || lanes == 2 || lanes == 4) && lanes <= widest_mask_lanes();
  if (available) lanes_switch().store(lanes);
  return available;
}

CoverageMask sphere_mask(const ConeFrame& cone, const SphereSampleTest& t) {
  const MaskSampleSet& s = mask_sample_set(cone);
  return with_mask_lanes([&](auto n) { return sphere_mask_lanes<decltype(n)::value>(s, t); },
                         [&] { return sphere_mask_avx2(s, t); });
}

CoverageMask plane_mask(const ConeFrame& cone, const PlaneView& p) {
  const MaskSampleSet& s = mask_sample_set(cone);
  return with_mask_lanes([&](auto n) { return plane_mask_lanes<decltype(n)::value>(s, p, cone.tan_a); },
                         [&] { return plane_mask_avx2(s, p, cone.tan_a); });
}

// Even-odd over the edges of the projected polygon, edge by edge over all 64 samples (the
// parities kept per sample; coverage_mask_kernels.h). Each edge is the canonical one of
// PolygonSampleTest (lower y first) and its straddle and side tests are evaluated exactly as
// there, so the bits are the same and two polygons sharing an edge still classify every
// sample alike.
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

// Classifies the polygon's edges; returns how many need testing (at most n, into `out`).
int mask_edges(const MaskSampleSet& s, const ProjectedPolygon& poly, MaskEdge* out) {
  const int n = poly.size();
  int m = 0;
  for (int i = 0, j = n - 1; i < n; j = i++) {
    UpwardEdge e;
    if (!upward_edge(poly[j], poly[i], &e)) continue;
    if (!(e.hi_y > s.y_min && e.lo_y <= s.y_max)) continue;
    const double end_x = e.lo_x + e.dx;
    const double x_lo = std::min(e.lo_x, end_x), x_hi = std::max(e.lo_x, end_x);
    const double margin = 1e-12 * (1.0 + std::fabs(e.lo_x) + std::fabs(e.dx));
    if (x_hi < s.x_min - margin) continue;
    out[m++] = {e, x_lo > s.x_max + margin};
  }
  return m;
}

}  // namespace

CoverageMask polygon_mask(const ConeFrame& cone, const ProjectedPolygon& poly) {
  const MaskSampleSet& s = mask_sample_set(cone);
  constexpr int kInlineEdges = 24;
  MaskEdge inline_edges[kInlineEdges];
  std::vector<MaskEdge> heap_edges;
  MaskEdge* edges = inline_edges;
  if (poly.size() > kInlineEdges) {
    heap_edges.resize(poly.size());
    edges = heap_edges.data();
  }
  const int m = mask_edges(s, poly, edges);
  if (m == 0) return 0;
  return with_mask_lanes([&](auto n) { return polygon_mask_lanes<decltype(n)::value>(s, edges, m); },
                         [&] { return polygon_mask_avx2(s, edges, m); });
}

}  // namespace coverage_detail

TangentPoint coverage_mask_sample(const ConeFrame& cone, int i) {
  if (i < 0 || i >= kMaskSamples) return {};
  // The positions the masks test.
  const MaskSampleSet& s = mask_sample_set(cone);
  return {s.x[i], s.y[i]};
}

}  // namespace ct
