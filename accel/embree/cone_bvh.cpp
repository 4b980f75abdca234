#include "accel/embree/cone_bvh.h"

#include <new>
#include <stdexcept>

#include "accel/embree/embree_device.h"
#include "core/util/stats.h"

namespace ct {

// Build-time nodes live in Embree's thread-local allocator; they are flattened into
// ConeBVH's arrays afterwards and freed with the RTCBVH.
struct ConeBVHBuilder {
  struct BuildNode {
    bool is_leaf;
  };
  struct Inner : BuildNode {
    unsigned n;
    BuildNode* child[4];
    RTCBounds bounds[4];
  };
  struct LeafNode : BuildNode {
    unsigned n;
    uint32_t prims[RTC_BUILD_MAX_PRIMITIVES_PER_LEAF];
  };

  static void* create_node(RTCThreadLocalAllocator alloc, unsigned count, void*) {
    void* mem = rtcThreadLocalAlloc(alloc, sizeof(Inner), 16);
    Inner* node = new (mem) Inner;
    node->is_leaf = false;
    node->n = count;
    for (BuildNode*& c : node->child) c = nullptr;
    return node;
  }
  static void set_children(void* node_ptr, void** children, unsigned count, void*) {
    Inner* node = static_cast<Inner*>(node_ptr);
    for (unsigned i = 0; i < count; ++i) node->child[i] = static_cast<BuildNode*>(children[i]);
    node->n = count;
  }
  static void set_bounds(void* node_ptr, const RTCBounds** bounds, unsigned count, void*) {
    Inner* node = static_cast<Inner*>(node_ptr);
    for (unsigned i = 0; i < count; ++i) node->bounds[i] = *bounds[i];
  }
  static void* create_leaf(RTCThreadLocalAllocator alloc, const RTCBuildPrimitive* prims, size_t count, void*) {
    void* mem = rtcThreadLocalAlloc(alloc, sizeof(LeafNode), 16);
    LeafNode* leaf = new (mem) LeafNode;
    leaf->is_leaf = true;
    leaf->n = static_cast<unsigned>(count);
    for (size_t i = 0; i < count; ++i) leaf->prims[i] = prims[i].primID;
    return leaf;
  }

  // Returns the flattened index of `node` (>= 0 inner, < 0 leaf).
  static int32_t flatten(ConeBVH& bvh, const BuildNode* node) {
    if (node->is_leaf) {
      const LeafNode* leaf = static_cast<const LeafNode*>(node);
      const int32_t index = static_cast<int32_t>(bvh.leaves_.size());
      bvh.leaves_.push_back({static_cast<uint32_t>(bvh.leaf_prims_.size()), leaf->n});
      bvh.leaf_prims_.insert(bvh.leaf_prims_.end(), leaf->prims, leaf->prims + leaf->n);
      return ~index;
    }
    const Inner* inner = static_cast<const Inner*>(node);
    const int32_t index = static_cast<int32_t>(bvh.nodes_.size());
    bvh.nodes_.emplace_back();
    ConeBVH::Node flat;
    for (int i = 0; i < 4; ++i) {
      flat.child[i] = ConeBVH::kEmpty;
      for (int a = 0; a < 3; ++a) {
        flat.lo[a][i] = INFINITY;
        flat.hi[a][i] = -INFINITY;
      }
    }
    for (unsigned i = 0; i < inner->n; ++i) {
      const RTCBounds& b = inner->bounds[i];
      flat.lo[0][i] = b.lower_x, flat.lo[1][i] = b.lower_y, flat.lo[2][i] = b.lower_z;
      flat.hi[0][i] = b.upper_x, flat.hi[1][i] = b.upper_y, flat.hi[2][i] = b.upper_z;
      flat.child[i] = flatten(bvh, inner->child[i]);
    }
    bvh.nodes_[index] = flat;
    return index;
  }
};

ConeBVH::ConeBVH(const Scene& scene) {
  const Stopwatch clock;
  const uint32_t finite = scene.first_plane();
  prim_lo_.resize(finite);
  prim_hi_.resize(finite);
  std::vector<RTCBuildPrimitive> prims(finite);
  for (uint32_t p = 0; p < finite; ++p) {
    const Box3 box = scene.prim_bounds(p);
    prim_lo_[p] = box.lo;
    prim_hi_[p] = box.hi;
    RTCBuildPrimitive& bp = prims[p];
    bp.lower_x = round_down(box.lo.x), bp.lower_y = round_down(box.lo.y), bp.lower_z = round_down(box.lo.z);
    bp.upper_x = round_up(box.hi.x), bp.upper_y = round_up(box.hi.y), bp.upper_z = round_up(box.hi.z);
    bp.geomID = 0;
    bp.primID = p;
  }
  if (finite > 0) {
    EmbreeDevice& device = EmbreeDevice::instance();
    RTCBVH bvh = rtcNewBVH(device.get());
    RTCBuildArguments args = rtcDefaultBuildArguments();
    args.buildQuality = RTC_BUILD_QUALITY_MEDIUM;  // HIGH adds spatial splits: not for user boxes
    args.maxBranchingFactor = 4;
    args.maxLeafSize = 4;
    args.bvh = bvh;
    args.primitives = prims.data();
    args.primitiveCount = prims.size();
    args.primitiveArrayCapacity = prims.size();
    args.createNode = &ConeBVHBuilder::create_node;
    args.setNodeChildren = &ConeBVHBuilder::set_children;
    args.setNodeBounds = &ConeBVHBuilder::set_bounds;
    args.createLeaf = &ConeBVHBuilder::create_leaf;
    void* root = rtcBuildBVH(&args);
    device.throw_on_error("building the cone BVH");
    if (!root) {
      rtcReleaseBVH(bvh);
      throw std::runtime_error("Embree: rtcBuildBVH returned no root");
    }
    root_ = ConeBVHBuilder::flatten(*this, static_cast<const ConeBVHBuilder::BuildNode*>(root));
    rtcReleaseBVH(bvh);
  }
  build_s_ = clock.seconds();
}

size_t ConeBVH::memory_bytes() const {
  return nodes_.size() * sizeof(Node) + leaves_.size() * sizeof(Leaf) + leaf_prims_.size() * sizeof(uint32_t) +
         (prim_lo_.size() + prim_hi_.size()) * sizeof(Vec3);
}

}  // namespace ct
