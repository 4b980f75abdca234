#include "accel/warnock.h"

#include <algorithm>
#include <cmath>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_group.h>

namespace ct {

WarnockCounters& WarnockCounters::operator+=(const WarnockCounters& o) {
  add_counters(*this, o, kWarnockCounters);
  return *this;
}

WarnockDriver::WarnockDriver(const Scene& scene, const Accel& root_accel, const Camera& camera,
                             WarnockOptions options)
    : scene_(scene), root_accel_(root_accel), camera_(camera), o_(options) {
  o_.min_block = std::max(1, o_.min_block);
}

void WarnockDriver::filter(const ConeFrame& block, std::span<const uint32_t> parent, std::vector<uint32_t>& out,
                           WarnockCounters& counters) const {
  out.clear();
  counters.block_inout_tests += parent.size();
  for (uint32_t p : parent)
    if (cone_may_touch(scene_, block, p)) out.push_back(p);
}

uint32_t WarnockDriver::opaque_cover(const ConeFrame& block, std::span<const uint32_t> list,
                                     WarnockCounters& counters) const {
  // The nearest candidate is the only one that can be in front of all the others.
  uint32_t best = UINT32_MAX;
  double best_far = INFINITY;
  for (uint32_t p : list) {
    const double f = far_visible_depth(scene_, p, block.apex);
    if (f < best_far) best_far = f, best = p;
  }
  if (best == UINT32_MAX || !scene_.opaque(best)) return UINT32_MAX;
  for (uint32_t q : list)
    if (q != best && !(near_depth(scene_, q, block.apex) > best_far)) return UINT32_MAX;
  // Pixel cones start at the hither distance: the cover must lie beyond it everywhere.
  if (near_depth(scene_, best, block.apex) < block.z_near) return UINT32_MAX;
  ConeHit h;
  ConeCounters cc;
  ++counters.block_coverage_evals;
  if (!cone_coverage(scene_, block, best, CoverageMethod::exact, &h, cc)) return UINT32_MAX;
  return h.coverage >= kFullCoverage ? best : UINT32_MAX;
}

void WarnockDriver::process(int x0, int y0, int x1, int y1, int depth, std::span<const uint32_t> parent,
                            int unchanged, const std::function<void(const WarnockBlock&)>& leaf,
                            WarnockCounters& counters) const {
  Cone cone = camera_.block_cone(x0, y0, x1, y1);
  // The cover rule compares against the nearest start of any pixel cone in the block.
  const ConeFrame frame = ConeFrame::from(cone);
  ++counters.blocks;
  std::vector<uint32_t> list;
  filter(frame, parent, list, counters);
  const uint64_t pixels = static_cast<uint64_t>(x1 - x0) * (y1 - y0);
  if (list.empty()) {
    ++counters.background_blocks;
    counters.background_pixels += pixels;
    leaf({x0, y0, x1, y1, depth, {}});
    return;
  }
  if (o_.opaque_cover && list.size() > 1) {
    ConeFrame hither = frame;
    hither.z_near = camera_.min_hither_distance(x0, y0, x1, y1);
    const uint32_t cover = opaque_cover(hither, list, counters);
    if (cover != UINT32_MAX) {
      ++counters.opaque_blocks;
      ++counters.leaf_blocks;
      const uint32_t one[1] = {cover};
      leaf({x0, y0, x1, y1, depth, std::span<const uint32_t>(one, 1)});
      return;
    }
  }
  unchanged = list.size() == parent.size() ? unchanged + 1 : 0;
  const bool small = x1 - x0 <= o_.min_block && y1 - y0 <= o_.min_block;
  if (small || (o_.stop_unchanged > 0 && unchanged >= o_.stop_unchanged)) {
    ++counters.leaf_blocks;
    leaf({x0, y0, x1, y1, depth, list});
    return;
  }
  const Split sp = split(x0, y0, x1, y1);
  const bool split_x = sp.x, split_y = sp.y;
  const int xm = sp.xm, ym = sp.ym;
  const int xs[3] = {x0, xm, x1}, ys[3] = {y0, ym, y1};
  struct Child {
    int x0, y0, x1, y1;
  };
  std::vector<Child> children;
  for (int j = 0; j < (split_y ? 2 : 1); ++j)
    for (int i = 0; i < (split_x ? 2 : 1); ++i)
      children.push_back({xs[i], ys[j], split_x ? xs[i + 1] : x1, split_y ? ys[j + 1] : y1});
  if (pixels > static_cast<uint64_t>(o_.parallel_area)) {
    tbb::task_group group;
    std::vector<WarnockCounters> child_counters(children.size());
    for (size_t c = 0; c < children.size(); ++c)
      group.run([&, c] {
        const Child& ch = children[c];
        process(ch.x0, ch.y0, ch.x1, ch.y1, depth + 1, list, unchanged, leaf, child_counters[c]);
      });
    group.wait();
    for (const WarnockCounters& c : child_counters) counters += c;
  } else {
    for (const Child& ch : children) process(ch.x0, ch.y0, ch.x1, ch.y1, depth + 1, list, unchanged, leaf, counters);
  }
}

WarnockDriver::Split WarnockDriver::split(int x0, int y0, int x1, int y1) const {
  const int w = x1 - x0, h = y1 - y0;
  Split s;
  s.x = w > o_.min_block && w * 2 > h;
  s.y = h > o_.min_block && h * 2 > w;
  s.xm = s.x ? x0 + w / 2 : x1;
  s.ym = s.y ? y0 + h / 2 : y1;
  return s;
}

std::array<int, 4> WarnockDriver::leaf_block_of(int x, int y) const {
  int x0 = 0, y0 = 0, x1 = camera_.width(), y1 = camera_.height();
  while (x1 - x0 > o_.min_block || y1 - y0 > o_.min_block) {
    const Split s = split(x0, y0, x1, y1);
    if (s.x) (x < s.xm ? x1 : x0) = s.xm;
    if (s.y) (y < s.ym ? y1 : y0) = s.ym;
  }
  return {x0, y0, x1, y1};
}

WarnockCounters WarnockDriver::run(const std::function<void(const WarnockBlock&)>& leaf) const {
  WarnockCounters counters;
  const Cone root = camera_.block_cone(0, 0, camera_.width(), camera_.height());
  const ConeFrame frame = ConeFrame::from(root);
  // The root list comes from the accelerator (brute force: every primitive); the root
  // block filters it like any other.
  std::vector<uint32_t> roots;
  auto visit = [&](uint32_t p) { roots.push_back(p); };
  ConeCounters culled;
  root_accel_.cone_candidates(frame, ConeKind::block, CandidateSink(visit), culled);
  std::sort(roots.begin(), roots.end());
  counters.root_candidates = roots.size();
  process(0, 0, camera_.width(), camera_.height(), 0, roots, 0, leaf, counters);
  return counters;
}

}  // namespace ct
