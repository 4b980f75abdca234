// Cone mode for one pixel: candidates (from the accelerator, or an inherited Warnock
// list) go through the quick in/out test and the coverage kernel; the K closest hits are
// shaded at their representative points and composited front to back over the background.
#pragma once

#include <span>
#include <vector>

#include "shading/integrator.h"

namespace ct {

class ConeRenderer final : public PixelRenderer {
 public:
  ConeRenderer(const Scene& scene, const Accel& accel, const CameraModel& camera, const RenderOptions& o)
      : scene_(scene), accel_(accel), camera_(camera), o_(o), merge_slack_(merge_slack(scene)) {}

  PixelResult render_pixel(int x, int y, RenderCounters& counters, PixelTrace* trace) const override;
  // The same pixel, testing exactly `candidates` instead of asking the accelerator.
  PixelResult render_pixel_from(int x, int y, std::span<const uint32_t> candidates, RenderCounters& counters,
                                PixelTrace* trace) const;
  // A pixel that no primitive can reach: background, no cone traced.
  PixelResult background() const;

 private:
  // gather(frame, visit, counters) calls visit(prim) for each candidate and counts them;
  // depth_limited: it heeds frame.z_far (culling does, an inherited list does not).
  template <class Gather>
  PixelResult render(int x, int y, Gather&& gather, bool depth_limited, RenderCounters& counters,
                     PixelTrace* trace) const;
  double settled_depth(const std::vector<ConeHit>& all, double cutoff, const ConeFrame& cone) const;
  static double merge_slack(const Scene& scene);
  Vec3 shade(const ConeHit& h, const Cone& cone, RenderCounters& counters) const;

  const Scene& scene_;
  const Accel& accel_;
  const CameraModel& camera_;
  RenderOptions o_;
  double merge_slack_;  // see merge_slack()
};

}  // namespace ct
