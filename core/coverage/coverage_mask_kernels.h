// The mask builders, written once over the lane types of coverage_mask_lanes.h and
// instantiated per instruction set: N = 1 and 2 in coverage_mask.cpp, N = 4 in
// coverage_mask_avx2.cpp (compiled for AVX2). Each tests N samples at a time with the sample
// tests of coverage_detail.h themselves (SphereSampleTest::inside, plane_contains_at,
// UpwardEdge), so every N sets the bits build_mask does one sample at a time.
//
// In the anonymous namespace of the lane types, for the same reason: one copy per file,
// compiled for that file's instruction set.
#pragma once

#include "core/coverage/coverage_detail.h"
#include "core/coverage/coverage_mask_lanes.h"

namespace ct::coverage_detail {
namespace {

template <int N>
CoverageMask sphere_mask_lanes(const MaskSampleSet& s, const SphereSampleTest& t) {
  using D = DoubleLanes<N>;
  CoverageMask m = 0;
  for (int i = 0; i < kMaskSamples; i += N)
    m |= lane_bits(t.inside(D::load(s.x + i), D::load(s.y + i), D::load(s.r2 + i))) << i;
  return m;
}

template <int N>
CoverageMask plane_mask_lanes(const MaskSampleSet& s, const PlaneView& p, double tan_a) {
  using D = DoubleLanes<N>;
  CoverageMask m = 0;
  for (int i = 0; i < kMaskSamples; i += N)
    m |= lane_bits(plane_contains_at(p, tan_a, D::load(s.x + i), D::load(s.y + i))) << i;
  return m;
}

// Whether the rays from a group of samples towards +x cross one edge: the full test, the
// straddle test alone (MaskEdge::straddle_only), or no edge.
template <int N>
struct CrossingTest {
  UpwardEdge e;
  LaneMask<N> operator()(DoubleLanes<N> x, DoubleLanes<N> y) const { return e.straddles(y) & e.left_of(x, y); }
};
template <int N>
struct StraddleTest {
  UpwardEdge e;
  LaneMask<N> operator()(DoubleLanes<N>, DoubleLanes<N> y) const { return e.straddles(y); }
};
template <int N>
struct NoEdge {
  LaneMask<N> operator()(DoubleLanes<N>, DoubleLanes<N>) const { return LaneMask<N>::none(); }
};

// parity ^= a ^ b over every group of samples (parity = a ^ b when `first`): two edges per
// pass, so the parities are loaded and stored once per pair of edges.
template <int N, class A, class B>
void apply_edges(const MaskSampleSet& s, LaneMask<N>* parity, bool first, const A& a, const B& b) {
  using D = DoubleLanes<N>;
  constexpr int kGroups = kMaskSamples / N;
  if (first) {
    for (int k = 0; k < kGroups; ++k) {
      const D x = D::load(s.x + N * k), y = D::load(s.y + N * k);
      parity[k] = a(x, y) ^ b(x, y);
    }
  } else {
    for (int k = 0; k < kGroups; ++k) {
      const D x = D::load(s.x + N * k), y = D::load(s.y + N * k);
      parity[k] = parity[k] ^ (a(x, y) ^ b(x, y));
    }
  }
}

template <int N, class A>
void apply_edge_pair(const MaskSampleSet& s, LaneMask<N>* parity, bool first, const A& a, const MaskEdge* b) {
  if (b == nullptr) return apply_edges<N>(s, parity, first, a, NoEdge<N>{});
  if (b->straddle_only) return apply_edges<N>(s, parity, first, a, StraddleTest<N>{*b});
  apply_edges<N>(s, parity, first, a, CrossingTest<N>{*b});
}

// Even-odd parity over `count` edges (count >= 1), edge by edge over all samples.
template <int N>
CoverageMask polygon_mask_lanes(const MaskSampleSet& s, const MaskEdge* edges, int count) {
  LaneMask<N> parity[kMaskSamples / N];
  for (int e = 0; e < count; e += 2) {
    const MaskEdge* second = e + 1 < count ? &edges[e + 1] : nullptr;
    if (edges[e].straddle_only) {
      apply_edge_pair<N>(s, parity, e == 0, StraddleTest<N>{edges[e]}, second);
    } else {
      apply_edge_pair<N>(s, parity, e == 0, CrossingTest<N>{edges[e]}, second);
    }
  }
  return mask_bits<N>(parity);
}

}  // namespace
}  // namespace ct::coverage_detail
