// The Warnock driver: recursive screen-space cone subdivision (the paper's "Reducing
// Intersection Calculations"). The screen splits recursively into blocks; each block gets
// a cone enclosing the cones of all its pixels, and the block's candidate list is its
// parent's list filtered by the quick in/out test against the block cone. Every early stop
// is exact, because pixels still run the exact tests on the list they inherit:
//  - an empty list: the block is background, its pixels' cones are never traced;
//  - one opaque primitive covering the whole block cone in front of all the others: the
//    list shrinks to that primitive (the others are hidden in every pixel);
//  - the block reaches --warnock-min-block, or its list stayed unchanged for
//    `stop_unchanged` levels in a row: its pixels are traced on the list.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "accel/accel.h"
#include "core/camera.h"
#include "core/geometry/cone_hit.h"
#include "core/util/counter_table.h"

namespace ct {

struct WarnockOptions {
  int min_block = 4;       // blocks at most this wide and high go to the pixels
  int stop_unchanged = 0;  // stop after this many levels without a change (0: never)
  bool opaque_cover = true;
  int parallel_area = 64 * 64;  // blocks larger than this recurse in parallel
};

struct WarnockCounters {
  uint64_t blocks = 0;
  uint64_t block_inout_tests = 0;
  uint64_t block_coverage_evals = 0;
  uint64_t background_blocks = 0, background_pixels = 0;
  uint64_t opaque_blocks = 0;
  uint64_t leaf_blocks = 0;
  uint64_t root_candidates = 0;
  WarnockCounters& operator+=(const WarnockCounters& o);
};

// Each counter of the block level, as the stats JSON's "warnock" section names it.
inline constexpr Counter<WarnockCounters> kWarnockCounters[] = {
    {"blocks", "blocks", &WarnockCounters::blocks, "block cones traced"},
    {"block_inout_tests", "block in/out tests", &WarnockCounters::block_inout_tests,
     "in/out tests against block cones (the root list included)"},
    {"block_coverage_evals", "block coverage evaluations", &WarnockCounters::block_coverage_evals,
     "opaque-cover checks of block cones"},
    {"background_blocks", "background blocks", &WarnockCounters::background_blocks, "blocks no primitive reaches"},
    {"background_pixels", "background pixels", &WarnockCounters::background_pixels,
     "pixels of background blocks (no cone traced)"},
    {"opaque_blocks", "opaque blocks", &WarnockCounters::opaque_blocks,
     "blocks an opaque primitive covers in front of the rest (the list shrinks to it)"},
    {"leaf_blocks", "leaf blocks", &WarnockCounters::leaf_blocks, "blocks whose pixels were traced"},
    {"root_candidates", "root candidates", &WarnockCounters::root_candidates, "candidates of the whole image's cone"},
};

// What the driver hands to the integrator: a block of pixels [x0, x1) x [y0, y1) at
// recursion depth `depth` (0: the whole image), with the candidates its pixels must test
// (empty: background).
struct WarnockBlock {
  int x0, y0, x1, y1, depth;
  std::span<const uint32_t> candidates;
};

class WarnockDriver {
 public:
  WarnockDriver(const Scene& scene, const Accel& root_accel, const Camera& camera, WarnockOptions options);

  // Visits every pixel of the image exactly once, through `leaf` (called concurrently from
  // worker threads; blocks are disjoint). Returns the block-level counters.
  WarnockCounters run(const std::function<void(const WarnockBlock&)>& leaf) const;

  // The leaf block that holds pixel (x, y) when the recursion runs down to --warnock-min-block
  // (the early stops aside: background, an opaque cover, stop_unchanged), as [x0, y0, x1, y1).
  // Geometry only: no test runs.
  std::array<int, 4> leaf_block_of(int x, int y) const;

  // The list a block cone keeps of its parent's (exposed for the conservativeness tests).
  void filter(const ConeFrame& block, std::span<const uint32_t> parent, std::vector<uint32_t>& out,
              WarnockCounters& counters) const;

 private:
  void process(int x0, int y0, int x1, int y1, int depth, std::span<const uint32_t> parent, int unchanged,
               const std::function<void(const WarnockBlock&)>& leaf, WarnockCounters& counters) const;
  // How a block splits: the longer side in two (both when they are near equal), so that
  // children stay near square; neither once both sides are at most min_block.
  struct Split {
    bool x, y;
    int xm, ym;  // where (x1, y1 along a side that does not split)
  };
  Split split(int x0, int y0, int x1, int y1) const;
  // The primitive that covers the whole cone in front of all others, or UINT32_MAX.
  uint32_t opaque_cover(const ConeFrame& block, std::span<const uint32_t> list, WarnockCounters& counters) const;

  const Scene& scene_;
  const Accel& root_accel_;
  const Camera& camera_;
  WarnockOptions o_;
};

}  // namespace ct
