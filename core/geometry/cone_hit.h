// One cone against one primitive: the quick in/out test, then the coverage kernel, then a
// compact preliminary hit (Mitsuba's PreliminaryIntersection idea): depth, coverage, mask
// and the representative point where the primitive actually lies inside the cone.
#pragma once

#include <cstdint>

#include "core/cone_counters.h"
#include "core/coverage/coverage.h"
#include "core/scene.h"

namespace ct {

// Coverage at or below this is not a hit (see cone_coverage).
constexpr double kMinHitCoverage = 1e-12;
// Coverage at or above this covers the whole cone: nothing behind an opaque primitive
// that covers this much (with a full mask) can contribute to the pixel.
constexpr double kFullCoverage = 1.0 - 1e-9;

struct ConeHit {
  double depth = 0;  // distance from the apex to the representative point
  uint32_t prim = 0;
  bool faces_apex = true;  // a polygon's geometric normal points to the apex's side
  double coverage = 0;     // fraction of the cone, (0, 1]
  CoverageMask mask = 0;   // sample directions covered (kFullMask when coverage is 1)
  Vec3 point;              // representative point: centroid direction of the covered part
  Vec3 normal;             // shading normal there, facing the apex
  double footprint = 0;    // cone radius at the representative point
};

enum class ConeKind : uint8_t { primary, shadow, ambient, reflection, refraction, block, count };
const char* cone_kind_name(ConeKind k);

// Depth bounds of a primitive seen from `apex`: a lower bound of the distance to any of
// its points, and an upper bound of the distance to any point of it visible from outside.
// Hits are ordered by the distance of their representative point, which lies in between.
double near_depth(const Scene& scene, uint32_t prim, const Vec3& apex);
double far_visible_depth(const Scene& scene, uint32_t prim, const Vec3& apex);

// The quick in/out test alone (counted as an in/out test by the caller).
bool cone_may_touch(const Scene& scene, const ConeFrame& cone, uint32_t prim);

// Coverage of `prim` by the cone and, when > 0 within the cone's depth range, the hit.
// Counts one coverage evaluation (and one hit).
bool cone_coverage(const Scene& scene, const ConeFrame& cone, uint32_t prim, CoverageMethod method, ConeHit* hit,
                   ConeCounters& counters);

// Both steps for one candidate.
inline bool test_candidate(const Scene& scene, const ConeFrame& cone, uint32_t prim, CoverageMethod method,
                           ConeHit* hit, ConeCounters& counters) {
  ++counters.candidates;
  ++counters.inout_tests;
  if (!cone_may_touch(scene, cone, prim)) return false;
  return cone_coverage(scene, cone, prim, method, hit, counters);
}

}  // namespace ct
