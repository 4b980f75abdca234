// Fat rays: culling for one family of cones that share an apex and a spread (every
// primary cone of a pinhole camera). Each primitive's box is grown by the family's cone
// radius at the box's farthest distance from the apex, so a cone can touch the primitive
// only if its axis ray pierces the grown box; Embree's own traversal (rtcIntersect1 with a
// user geometry that records every primitive and never reports a hit) then finds them all.
#pragma once

#include <cstdint>
#include <vector>

#include "accel/accel.h"
#include "core/scene.h"

struct RTCSceneTy;

namespace ct {

class FatRayCuller {
 public:
  FatRayCuller(const Scene& scene, const Vec3& apex, double tan_spread);
  ~FatRayCuller();
  FatRayCuller(const FatRayCuller&) = delete;
  FatRayCuller& operator=(const FatRayCuller&) = delete;

  // True when the cone belongs to the family the boxes were grown for.
  bool serves(const ConeFrame& cone) const;
  // Every finite primitive whose grown box the cone's axis pierces: a superset of those the
  // cone may touch (planes are the caller's).
  void candidates(const ConeFrame& cone, const CandidateSink& sink) const;

  double build_seconds() const { return build_s_; }

  // Used by the Embree bounds callback while building.
  const Vec3& grown_lo(uint32_t p) const { return grown_lo_[p]; }
  const Vec3& grown_hi(uint32_t p) const { return grown_hi_[p]; }

 private:
  Vec3 apex_;
  double tan_spread_;
  std::vector<Vec3> grown_lo_, grown_hi_;  // during the build only
  RTCSceneTy* rtc_scene_ = nullptr;
  double build_s_ = 0;
};

}  // namespace ct
