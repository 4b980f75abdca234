// The Embree-backed accelerators behind --accel:
//  embree-box     every cone through the cone BVH (rtcBuildBVH + our cone traversal);
//  embree-fatray  primary cones through fat rays, every other cone kind through the cone BVH;
// both trace rays (ray mode, hard shadows) through the Embree ray scene. Infinite planes
// are outside every BVH and handed to every cone.
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "accel/accel.h"
#include "accel/embree/cone_bvh.h"
#include "accel/embree/embree_device.h"
#include "accel/embree/embree_fatray.h"
#include "accel/embree/embree_ray_scene.h"
#include "core/limits.h"
#include "core/util/stats.h"

namespace ct {

namespace {

double max_abs(const Vec3& p) { return std::fmax(std::fabs(p.x), std::fmax(std::fabs(p.y), std::fabs(p.z))); }

// Embree builds and traces in float and asserts (aborts) on boxes beyond float's range and
// on rays whose origin exceeds about 1.8e18. The loaders keep every scene within
// kMaxCoordinate (core/limits.h); this guard turns any other way here into a clear
// error instead of an abort inside Embree.
void check_embree_range(const Scene& scene, const Vec3& eye) {
  Box3 b = scene.finite_bounds();
  b.extend(eye);
  for (const Light& l : scene.lights) b.extend(l.position);
  if (!(std::fmax(max_abs(b.lo), max_abs(b.hi)) <= kEmbreeSafeMagnitude))
    throw std::runtime_error(
        "the scene reaches beyond " + power_of_ten_text(kEmbreeSafeMagnitude) +
        ", which Embree cannot handle in float (the loaders' range check should have rejected it: "
        "core/scene_io/scene_ranges.h)");
}

// Whether fat rays stay within Embree's range: every primitive grows by the primary cones'
// radius at its distance, which a nearly 180-degree view makes a thousand times that
// distance. Where it would not, the cone BVH serves the primary cones too (same images).
bool fat_rays_fit(const Scene& scene, const CullingHints& hints) {
  const Box3 b = scene.finite_bounds();
  if (b.empty()) return true;
  const double reach = std::fmax(max_abs(b.lo - hints.eye), max_abs(b.hi - hints.eye)) * std::sqrt(3.0);
  const double grown = std::fmax(max_abs(b.lo), max_abs(b.hi)) + reach * (hints.primary_tan_spread + 1e-6) * 2;
  return grown <= kEmbreeSafeMagnitude;
}

class EmbreeAccel final : public Accel {
 public:
  EmbreeAccel(AccelKind kind, const Scene& scene, const CullingHints& hints, const std::string& chosen_by)
      : kind_(kind), scene_(scene) {
    check_embree_range(scene, hints.eye);
    EmbreeDevice& device = EmbreeDevice::instance();
    const int64_t before = device.bytes_in_use();
    const Stopwatch clock;
    box_ = std::make_unique<ConeBVH>(scene);
    // Fat rays serve the primary cones only; the cone BVH serves every other kind.
    std::string why = chosen_by.empty() ? "" : " (" + chosen_by + ")";
    if (kind_ == AccelKind::embree_fatray && !fat_rays_fit(scene, hints))
      why += " (fat rays would grow the scene beyond Embree's float range: the cone BVH serves every cone)";
    else if (kind_ == AccelKind::embree_fatray)
      fat_ = std::make_unique<FatRayCuller>(scene, hints.eye, hints.primary_tan_spread);
    aimed_ = hints;
    rays_ = std::make_unique<EmbreeRayScene>(scene, hints.float_triangles);
    build_.build_s = clock.seconds();
    const int64_t embree_bytes = device.bytes_in_use() - before;
    build_.memory_bytes = static_cast<uint64_t>(std::max<int64_t>(embree_bytes, 0)) + box_->memory_bytes();
    build_.description = std::string(name_of(kind_)) + why + " (Embree " + device.version() + "): cone BVH " +
                         std::to_string(box_->node_count()) + " nodes" +
                         (fat_ ? ", fat rays over " + std::to_string(fat_->prism_quad_count()) + " prism quads"
                               : "") +
                         ", ray scene " + std::to_string(rays_->triangle_count()) + " float triangles + " +
                         std::to_string(rays_->user_count()) + " exact primitives";
    first_plane_ = scene.first_plane();
  }

  AccelKind kind() const override { return kind_; }

  // Only the fat rays depend on the camera; a camera whose eye or spread they do not fit
  // leaves the cone BVH serving every cone (the same images), as at the first build.
  bool aim_primary_cones(const CullingHints& hints) override {
    if (kind_ != AccelKind::embree_fatray) return false;
    if (hints.eye.x == aimed_.eye.x && hints.eye.y == aimed_.eye.y && hints.eye.z == aimed_.eye.z &&
        hints.primary_tan_spread == aimed_.primary_tan_spread)
      return false;
    check_embree_range(scene_, hints.eye);
    fat_.reset();
    if (fat_rays_fit(scene_, hints))
      fat_ = std::make_unique<FatRayCuller>(scene_, hints.eye, hints.primary_tan_spread);
    aimed_ = hints;
    return true;
  }

  void cone_candidates(const ConeFrame& cone, ConeKind kind, const CandidateSink& sink,
                       ConeCounters& counters) const override {
    uint64_t handed = 0;
    auto keep = [&](uint32_t p) {
      ++handed;
      sink(p);
    };
    if (fat_ && kind == ConeKind::primary && fat_->serves(cone)) {
      fat_->candidates(cone, CandidateSink(keep));
    } else {
      box_->traverse(cone, keep);
    }
    for (uint32_t p = first_plane_; p < scene_.prim_count(); ++p) keep(p);
    counters.candidates += handed;
  }

  bool batches_primary_cones() const override { return fat_ != nullptr; }
  bool primary_candidates(const ConeFrame* cones, int n, std::vector<uint32_t>* out) const override {
    static_assert(kConeBatch == FatRayCuller::kPacket);
    if (!fat_ || n < 1 || n > kConeBatch) return false;
    for (int i = 0; i < n; ++i)
      if (!fat_->serves(cones[i])) return false;
    fat_->candidates(cones, n, out);
    for (int i = 0; i < n; ++i)
      for (uint32_t p = first_plane_; p < scene_.prim_count(); ++p) out[i].push_back(p);
    return true;
  }

  bool ray_closest(const Ray& ray, RayHit* hit, uint64_t* tests) const override {
    return rays_->closest(ray, hit, tests);
  }
  bool ray_occluded(const Ray& ray, uint32_t self, uint64_t* tests) const override {
    return rays_->occluded(ray, self, tests);
  }

 private:
  AccelKind kind_;
  const Scene& scene_;
  std::unique_ptr<ConeBVH> box_;
  std::unique_ptr<FatRayCuller> fat_;
  CullingHints aimed_;  // what fat_ was built for
  std::unique_ptr<EmbreeRayScene> rays_;
  uint32_t first_plane_ = 0;
};

}  // namespace

std::unique_ptr<Accel> make_embree_accel(AccelKind kind, const Scene& scene, const CullingHints& hints,
                                         const std::string& chosen_by) {
  if (kind != AccelKind::embree_box && kind != AccelKind::embree_fatray)
    throw std::invalid_argument(std::string("make_embree_accel: not an Embree strategy: ") + name_of(kind));
  return std::make_unique<EmbreeAccel>(kind, scene, hints, chosen_by);
}

}  // namespace ct
