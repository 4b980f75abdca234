// A BVH for cones: built by Embree's SAH builder (rtcBuildBVH) into node types of our own,
// traversed by our own cone-vs-box test. Why this and not rtcPointQuery or rtcCollide:
// Embree 3 has no cone query; a point query or collision needs the cone as a chain of
// spheres, about ln(t_far / t_near) / (3.5 tan A) of them, i.e. ~1,200 for one primary cone
// of a 512-pixel image over three decades of depth (DESIGN.md). Our own traversal tests a
// node once against the whole cone, for any apex, spread and depth range, so one BVH
// serves every cone kind (primary, shadow, Warnock block).
#pragma once

#include <bit>
#include <cstdint>
#include <vector>

#include "accel/cone_box.h"
#include "accel/cone_box_node.h"
#include "core/scene.h"

namespace ct {

class ConeBVH {
 public:
  explicit ConeBVH(const Scene& scene);

  // Calls visit(prim) for every finite primitive whose own (exact, double) box the cone may
  // touch: the candidates for the quick in/out test, which the caller runs. Planes are not
  // in the BVH (the caller adds them).
  template <class F>
  void traverse(const ConeFrame& cone, F&& visit) const;

  size_t node_count() const { return nodes_.size(); }
  size_t memory_bytes() const;
  double build_seconds() const { return build_s_; }

 private:
  // 4-wide node: child >= 0 is a node index, child < 0 is leaf ~child, kEmpty is unused.
  static constexpr int32_t kEmpty = INT32_MIN;
  struct Node {
    float lo[3][4], hi[3][4];
    int32_t child[4];
  };
  struct Leaf {
    uint32_t first, count;  // into leaf_prims_
  };
  friend struct ConeBVHBuilder;

  std::vector<Node> nodes_;
  std::vector<Leaf> leaves_;
  std::vector<uint32_t> leaf_prims_;
  std::vector<Vec3> prim_lo_, prim_hi_;  // exact (double) boxes, tested before a visit
  int32_t root_ = kEmpty;
  double build_s_ = 0;
};

template <class F>
void ConeBVH::traverse(const ConeFrame& cone, F&& visit) const {
  if (root_ == kEmpty) return;
  const ConeBoxQuery query = ConeBoxQuery::from(cone);
  const ConeBoxTests tests = cone_box_tests();
  // The primitives of the leaves reached, tested four at a time (leaves hold one or two on
  // average) and visited in the order the leaves were reached.
  uint32_t batch[4];
  int pending = 0;
  auto test_batch = [&] {
    const unsigned touched = tests.prims(query, prim_lo_.data(), prim_hi_.data(), batch, pending);
    for (int i = 0; i < pending; ++i)
      if (touched >> i & 1) visit(batch[i]);
    pending = 0;
  };
  auto reach_leaf = [&](int32_t leaf_index) {
    const Leaf& leaf = leaves_[leaf_index];
    for (uint32_t k = 0; k < leaf.count; ++k) {
      batch[pending++] = leaf_prims_[leaf.first + k];
      if (pending == 4) test_batch();
    }
  };
  if (root_ < 0) {
    reach_leaf(~root_);
  } else {
    int32_t stack[256];
    int top = 0;
    stack[top++] = root_;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      // The children in index order, as the scalar test child by child would take them.
      for (unsigned touched = tests.children(query, n.lo, n.hi); touched != 0; touched &= touched - 1) {
        const int32_t c = n.child[std::countr_zero(touched)];
        if (c == kEmpty) continue;
        if (c < 0) reach_leaf(~c);
        else
          stack[top++] = c;
      }
    }
  }
  if (pending > 0) test_batch();
}

}  // namespace ct
