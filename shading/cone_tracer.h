// One cone, of any kind, to its hit list, in four stages:
//   gather     the candidates of a culling pass (from the accelerator or a list handed in);
//   test front to back   sorted by a lower bound of their depth, through the quick in/out
//              test and the coverage kernel, skipping what the hits so far already hide;
//   cut off    where the opaque hits so far hide everything behind (Cutoff), and how deep
//              culling must go before nothing can change the list (settled_depth);
//   build the hit list   the K closest, merged (build_hit_list).
// Shading and compositing the list belong to the caller (ConeRenderer for primary cones).
// What is kept does not depend on the order the candidates arrived in, so brute force,
// every culling strategy and the Warnock lists give the same hit lists.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "accel/accel.h"
#include "core/cone.h"
#include "core/geometry/cone_hit.h"
#include "core/scene.h"
#include "shading/composite.h"
#include "shading/list_end.h"
#include "shading/merge_index.h"
#include "shading/render_counters.h"
#include "shading/render_options.h"

namespace ct {

// Where the opaque hits found so far hide everything behind: hidden_after's end of the
// list of every hit so far. Kept in depth order as hits arrive (as build_hit_list orders
// them: depth, then id), so that finding it costs one pass over them, not a sort of every
// hit per hit: a cone over a sub-pixel sphereflake has dozens of hits, and re-sorting them
// all was quadratic.
class Cutoff {
 public:
  void reset(CompositeMethod method) {
    method_ = method;
    depth_ = INFINITY;
    union_ = 0;
    opaque_.clear();
  }
  double depth() const { return depth_; }
  // An opaque hit: the cutoff may move nearer.
  [[gnu::always_inline]] inline void add_opaque(const ConeHit& h);

 private:
  struct OpaqueHit {
    double depth;
    uint32_t prim;
    CoverageMask mask;
    bool full_cover;  // covers the whole cone (what scalar compositing hides behind)
  };
  CompositeMethod method_ = CompositeMethod::mask;
  double depth_ = INFINITY;
  CoverageMask union_ = 0;  // of the opaque hits' masks
  std::vector<OpaqueHit> opaque_;
};

// What tracing one cone keeps between its stages, reused from cone to cone by one thread
// (the tile loop owns one per worker, so the vectors keep their capacity). A cone traced
// while another's list is still in use (a secondary cone shading a hit) needs its own.
struct ConeScratch {
  std::vector<uint32_t> arrived;                    // the candidates of the current pass
  std::vector<uint32_t> seen;                       // those of the first pass, sorted (depth first's second pass)
  std::vector<std::pair<double, uint32_t>> sorted;  // survivors by nearer depth bound
  std::vector<ConeHit> all;                         // every hit so far
  ListEnd list_end;                                 // what lies behind the list's K-th entry (shading/list_end.h)
  MergeIndex merges;                                // what the hits so far may merge with
  Cutoff cutoff;
  uint64_t behind_list = 0;   // candidates list_end skipped
  HitList hits{kMaxHitList};  // the outcome
};

// Where a cone's candidates come from.
struct CandidateSource {
  enum Kind {
    culled,     // the accelerator culls every pass
    packet,     // `list` for the first pass (its packet culled it), the accelerator after
    inherited,  // `list` for the only pass: a Warnock block's, which knows no depth
  } kind = culled;
  std::span<const uint32_t> list;
  // Primitives the cone must not see: the surface a shadow cone leaves and its light's
  // emitter (shadow_cones.h).
  static constexpr uint32_t kNone = UINT32_MAX;
  uint32_t skip = kNone, skip_too = kNone;
};

// The outcome beside the scratch's hit list.
struct TracedCone {
  ConeCounters work;    // also added to the render's counters
  double settled;       // where culling could have stopped (settled_depth); infinite if nowhere
  uint64_t hits_found;  // hits before the list kept K
};

class ConeTracer {
 public:
  ConeTracer(const Scene& scene, const Accel& accel, const RenderOptions& o);

  // Traces `frame` to its hit list in s.hits. Depth first (when the source culls and the
  // options allow): the first culling pass stops at `first_depth`; the list is final if
  // what was found settles the cone before that depth (settled_depth), otherwise culling
  // runs again over the whole depth range and the new candidates are tested too. Either
  // way the list is the one a single pass would build.
  TracedCone trace(const ConeFrame& frame, ConeKind kind, const CandidateSource& source, double first_depth,
                   ConeScratch& s, RenderCounters& counters) const;
  const Accel& accel() const { return accel_; }

 private:
  // The stages are inlined into trace (always_inline; each is called from there only):
  // as calls they cost six_spheres 3% of its render's instructions under callgrind, a
  // scene of six spheres and a plane where a cone's fixed cost is most of its work.
  // Appends one pass's candidates to s.arrived and counts them.
  [[gnu::always_inline]] inline void gather(const ConeFrame& pass, ConeKind kind, const CandidateSource& source,
                                            bool first_pass, std::vector<uint32_t>& arrived, ConeCounters& cc) const;
  // Tests the candidates of one pass front to back; the cutoff and the hits carry over to
  // the next pass.
  [[gnu::always_inline]] inline void test_front_to_back(const ConeFrame& frame, ConeScratch& s, ConeCounters& cc,
                                                        RenderCounters& counters) const;
  // Whether a candidate beyond the cutoff is a piece of a visible polygon it would merge into.
  bool merges_into_visible(ConeScratch& s, uint32_t prim) const;
  double settled_depth(const std::vector<ConeHit>& all, double end, const ConeFrame& cone) const;
  // Builds the list of K from every hit into s.hits.
  [[gnu::always_inline]] inline void build_list(ConeScratch& s, int k, RenderCounters& counters) const;
  // K for cones of `kind`: RenderOptions::hitlist for those whose hits are shaded,
  // shadow_hitlist for those that only composite a transmittance.
  int list_size(ConeKind kind) const {
    return kind == ConeKind::shadow || kind == ConeKind::ambient ? o_.shadow_hitlist : o_.hitlist;
  }
  static double merge_slack(const Scene& scene);

  const Scene& scene_;
  const Accel& accel_;
  const RenderOptions& o_;
  double merge_slack_;  // see merge_slack()
  // Only the facets of tessellated cylinders have a front of their own to hide behind.
  bool back_facets_hide_;
};

}  // namespace ct
