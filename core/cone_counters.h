// What one cone kind's work counts, with DESIGN.md's definitions as the meanings.
#pragma once

#include <cstdint>
#include <span>

#include "core/util/counter_table.h"

namespace ct {

struct ConeCounters {
  uint64_t cones = 0, candidates = 0, inout_tests = 0, coverage_evals = 0, hits = 0;
  ConeCounters& operator+=(const ConeCounters& o);
};

inline constexpr Counter<ConeCounters> kConeCounters[] = {
    {"cones", "cones", &ConeCounters::cones, "cones traced"},
    {"candidates", "candidates", &ConeCounters::candidates,
     "primitives handed to the quick in/out test (by the culling stage or by the parent block's list)"},
    {"inout_tests", "in/out tests", &ConeCounters::inout_tests, "quick in/out tests run"},
    {"coverage_evals", "coverage evals", &ConeCounters::coverage_evals, "exact coverage computations run"},
    {"hits", "hits", &ConeCounters::hits, "primitives whose coverage of the cone is > 0"}};

// The work a pixel's cones did, each counter but `cones`: the count AOVs (count.NAME, in
// this order) and the per-cone figures.
inline constexpr std::span<const Counter<ConeCounters>> kConeWorkCounters = std::span(kConeCounters).subspan(1);

inline ConeCounters& ConeCounters::operator+=(const ConeCounters& o) {
  add_counters(*this, o, kConeCounters);
  return *this;
}

}  // namespace ct
