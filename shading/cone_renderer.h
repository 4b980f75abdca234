// Cone mode for one pixel: candidates (from the accelerator, or an inherited Warnock
// list) go through the quick in/out test and the coverage kernel; the K closest hits are
// shaded at their representative points and composited front to back over the background.
#pragma once

#include <atomic>
#include <cmath>
#include <span>
#include <vector>

#include "shading/integrator.h"

namespace ct {

class ConeRenderer final : public PixelRenderer {
 public:
  ConeRenderer(const Scene& scene, const Accel& accel, const Camera& camera, const RenderOptions& o)
      : scene_(scene), accel_(accel), camera_(camera), o_(o), merge_slack_(merge_slack(scene)), id_(next_id_++) {}

  PixelResult render_pixel(int x, int y, RenderCounters& counters, PixelTrace* trace) const override;
  // The same pixel, testing exactly `candidates` instead of asking the accelerator.
  PixelResult render_pixel_from(int x, int y, std::span<const uint32_t> candidates, RenderCounters& counters,
                                PixelTrace* trace) const;
  // A pixel that no primitive can reach: background, no cone traced.
  PixelResult background() const;

 private:
  // gather(frame, visit, counters, first_pass) calls visit(prim) for each candidate and
  // counts them; depth_limited: it heeds frame.z_far (culling does, an inherited list does
  // not), and the first pass then stops at first_depth.
  // `cone` is pixel (x, y)'s primary cone and `frame` its ConeFrame.
  template <class Gather>
  PixelResult render(int x, int y, const Cone& cone, const ConeFrame& frame, Gather&& gather,
                     bool depth_limited, double first_depth, RenderCounters& counters, PixelTrace* trace) const;
  // The settled depth of the last pixel this thread rendered, by renderer id (a renderer
  // made later at the same address must not read an earlier one's).
  struct Settled {
    uint64_t renderer = 0;
    int x = -2, y = -2;
    double depth = INFINITY;
  };
  static Settled& settled_left();
  // Where the first culling pass of pixel (x, y) stops: its left neighbour's settled
  // depth, grown by a margin; INFINITY when there is none.
  double first_pass_depth(int x, int y) const;
  // Per column, the settled depth of the last row this thread rendered there.
  struct SettledRow {
    uint64_t renderer = 0;
    std::vector<int> row;
    std::vector<double> depth;
  };
  static SettledRow& settled_above();
  // The settled depth of the pixel above, grown by the margin, when this thread rendered it
  // within the same tile; `fallback` otherwise.
  double first_pass_depth_from_above(int x, int y, double fallback) const;
  // Pixel (x, y)'s candidates from its packet of neighbouring cones (culled when the
  // packet's first pixel asks), the depth its first pass stopped at, and its cone and
  // frame as the packet made them; nullptr when the accelerator could not cull them as a
  // packet.
  struct PacketCone {
    const std::vector<uint32_t>* candidates;
    double first_depth;
    const Cone* cone;
    const ConeFrame* frame;
  };
  PacketCone packet_candidates(int x, int y) const;
  double settled_depth(const std::vector<ConeHit>& all, double end, const ConeFrame& cone) const;
  static double merge_slack(const Scene& scene);
  Vec3 shade(const ConeHit& h, const Cone& cone, RenderCounters& counters) const;

  const Scene& scene_;
  const Accel& accel_;
  const Camera& camera_;
  RenderOptions o_;
  double merge_slack_;  // see merge_slack()
  uint64_t id_;         // unique per renderer, for the per-thread caches
  static std::atomic<uint64_t> next_id_;
};

}  // namespace ct
