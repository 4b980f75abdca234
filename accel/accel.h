// The accelerator interface: which primitives must a cone test, and what does a ray hit.
// Every strategy is conservative (never drops a primitive the cone touches); brute force
// is the oracle the others are tested against.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "core/cone.h"
#include "core/enum_names.h"
#include "core/geometry/cone_hit.h"
#include "core/geometry/ray_intersect.h"
#include "core/scene.h"

namespace ct {

enum class AccelKind { brute, embree_box, embree_fatray, automatic };
inline constexpr EnumName<AccelKind> kAccelNames[] = {
    {AccelKind::brute, "brute", "every cone tests every primitive"},
    {AccelKind::embree_box, "embree-box", "a BVH of boxes, each tested against the cone"},
    {AccelKind::embree_fatray, "embree-fatray",
     "each cone's axis through Embree against primitives fattened by its radius"},
    {AccelKind::automatic, "auto", "one of them, chosen by the scene and the resolution"}};
constexpr std::span<const EnumName<AccelKind>> enum_names(AccelKind) { return kAccelNames; }

// Receives candidate primitive ids. Cheap to call: a function pointer and a context.
class CandidateSink {
 public:
  template <class F>
  requires(!std::is_same_v<std::remove_cv_t<F>, CandidateSink>) explicit CandidateSink(F& f)
      : ctx_(&f), fn_([](void* c, uint32_t prim) { (*static_cast<F*>(c))(prim); }) {}
  void operator()(uint32_t prim) const { fn_(ctx_, prim); }

 private:
  void* ctx_;
  void (*fn_)(void*, uint32_t);
};

struct BuildInfo {
  double build_s = 0;
  uint64_t memory_bytes = 0;  // accelerator memory, as reported by the library
  std::string description;
};

// What the accelerator may know about the cones it will be asked about (all primary cones
// share the eye and one spread: fat rays exploit it), and how it may trace rays.
struct CullingHints {
  Vec3 eye;
  double primary_tan_spread = 0;
  // Rays through Embree's float triangles for convex polygons: ~1.3x faster rays (SPD,
  // BENCHMARKS.md), but near an edge an answer can differ from brute force's double test.
  bool float_triangles = false;
};

// How Embree's rays meet polygons (CullingHints::float_triangles).
enum class RayPrecision { exact, float_triangles };
inline constexpr EnumName<RayPrecision> kRayPrecisionNames[] = {
    {RayPrecision::exact, "exact", "every primitive tested in double, equal to brute force"},
    {RayPrecision::float_triangles, "float", "convex polygons as Embree's float triangles, faster"}};
constexpr std::span<const EnumName<RayPrecision>> enum_names(RayPrecision) { return kRayPrecisionNames; }

class Accel {
 public:
  virtual ~Accel() = default;
  virtual AccelKind kind() const = 0;
  const BuildInfo& build_info() const { return build_; }

  // Calls `sink` once for every primitive that culling keeps for the cone: a superset of
  // those that touch it within its depth range. Adds them to `counters.candidates`
  // (DESIGN.md: what culling hands to the quick in/out test, brute force: every primitive).
  // The caller runs the in/out test (see ConeTracer::test_front_to_back for when).
  // Culling's own box tests are not counted (its time is).
  virtual void cone_candidates(const ConeFrame& cone, ConeKind kind, const CandidateSink& sink,
                               ConeCounters& counters) const = 0;
  // Primary cones of up to kConeBatch neighbouring pixels at once: out[i] gets cone i's
  // candidates, as cone_candidates would hand them (in another order), and none are
  // counted. False when this accelerator has no faster way for them than one by one.
  static constexpr int kConeBatch = 8;
  virtual bool batches_primary_cones() const { return false; }
  virtual bool primary_candidates(const ConeFrame* /*cones*/, int /*n*/, std::vector<uint32_t>* /*out*/) const {
    return false;
  }
  // Closest hit along the ray; counts the primitives it tested in *tests when known.
  virtual bool ray_closest(const Ray& ray, RayHit* hit, uint64_t* tests) const = 0;
  // Any hit in (t_min, t_max), ignoring `self` where it cannot block (see occludes()).
  virtual bool ray_occluded(const Ray& ray, uint32_t self, uint64_t* tests) const = 0;
  // Points the part built for the primary cones' family (fat rays: the eye and the spread)
  // at another camera's, for the next frame of a batch: the rest (the cone BVH, the ray
  // scene) depends on the scene only and stays. True when something was rebuilt. Brute
  // force and the cone BVH know nothing of the camera: nothing to do.
  virtual bool aim_primary_cones(const CullingHints& /*hints*/) { return false; }

 protected:
  BuildInfo build_;
};

// `chosen_by` (if any) says why, in the description.
std::unique_ptr<Accel> make_brute_force_accel(const Scene& scene, const std::string& chosen_by = "");
// kind: embree_box or embree_fatray; `chosen_by` (if any) says why, in the description.
std::unique_ptr<Accel> make_embree_accel(AccelKind kind, const Scene& scene, const CullingHints& hints,
                                         const std::string& chosen_by = "");

// How much fat rays fatten the scene's polygons: the median over polygons of the primary
// cones' radius at a polygon over the polygon's bounding radius (0 without polygons).
// Small in a detailed image (0.06-0.13 on SPD's meshes at 513x513), 1-13 in a thumbnail.
double median_polygon_fattening(const Scene& scene, const CullingHints& hints);

// What `automatic` picks for this scene and these cones, and why.
struct AccelChoice {
  AccelKind kind;
  std::string why;
};
AccelChoice choose_accel(const Scene& scene, const CullingHints& hints);

// The accelerator's memory at its peak (building), estimated from the scene's counts
// before it is built: bytes per primitive as measured (BENCHMARKS.md: the cone BVH 121-320,
// fat rays 283-705 with their polygon prisms) with room for the build's temporaries. `kind`
// is not `automatic` (resolve it with choose_accel first).
uint64_t accel_memory_estimate(AccelKind kind, const Scene& scene);

// Builds the requested accelerator (`automatic` picks by scene statistics: choose_accel).
std::unique_ptr<Accel> make_accel(AccelKind kind, const Scene& scene, const CullingHints& hints);

}  // namespace ct
