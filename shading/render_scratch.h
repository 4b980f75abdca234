// What one worker thread keeps from pixel to pixel: the scratch of the cone it traces, the
// fat-ray packet of the run it renders, and what depth-first culling hands on from the
// pixels it rendered before. The tile loop owns one per worker and passes it in; nothing
// else of a render is per thread.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "accel/accel.h"
#include "core/cone.h"
#include "shading/cone_tracer.h"
#include "shading/shadow_cones.h"

namespace ct {

// The primary cones of up to Accel::kConeBatch neighbouring pixels of one row, culled at
// once when the first of them is rendered: pixels [x0, x0 + n).
struct PrimaryPacket {
  static constexpr int kBatch = Accel::kConeBatch;
  int x0 = 0, n = 0;
  double first_depth[kBatch];  // each cone's first-pass depth limit
  std::vector<uint32_t> lists[kBatch];
  // Each pixel's cone and frame (its z_far unclamped), as the packet made them.
  Cone cones[kBatch];
  ConeFrame frames[kBatch];
  bool holds(int x) const { return x >= x0 && x < x0 + n; }
};

// Where the hit lists of pixels this thread rendered settled (ConeTracer::trace's
// `settled`): the last pixel's, which the next pixel of its run reads, and per column the
// last row's, which the run below reads for its packets (their cones are culled before
// the left neighbour of each is settled).
struct SettledDepths {
  double left = INFINITY;
  std::vector<double> above;  // by column
  void settle(int x, double depth) {
    left = depth;
    if (static_cast<size_t>(x) >= above.size()) above.resize(x + 1, INFINITY);
    above[x] = depth;
  }
};

struct RenderScratch {
  ConeScratch primary;
  ShadowScratch shadow;             // a shadow cone's, traced while the primary cone's list is shaded
  ConeScratch ambient;              // an ambient cone's, likewise
  std::vector<ConeScratch> bounce;  // the secondary cones', one per depth (grown to --bounces)
  int secondary_left = 0;           // secondary cones the current primary cone may still trace
  uint32_t unsure = 0;              // hybrid mode: the current primary cone's UnsureBits so far
  PrimaryPacket packet;
  SettledDepths settled;
};

}  // namespace ct
