// Brute force: every cone tests every primitive. The oracle for every accelerated path
// and the denominator of every "tests removed" figure.
#include <chrono>

#include "accel/accel.h"

namespace ct {

namespace {

class BruteForce final : public Accel {
 public:
  BruteForce(const Scene& scene, const std::string& chosen_by) : scene_(scene) {
    build_.description = "brute force over " + std::to_string(scene.prim_count()) + " primitives" +
                         (chosen_by.empty() ? "" : " (" + chosen_by + ")");
  }
  AccelKind kind() const override { return AccelKind::brute; }

  void cone_candidates(const ConeFrame&, ConeKind, const CandidateSink& sink, ConeCounters& counters) const override {
    const uint32_t n = scene_.prim_count();
    counters.candidates += n;
    for (uint32_t p = 0; p < n; ++p) sink(p);
  }

  bool ray_closest(const Ray& ray, RayHit* hit, uint64_t* tests) const override {
    const uint32_t n = scene_.prim_count();
    bool any = false;
    for (uint32_t p = 0; p < n; ++p) any |= intersect_primitive(scene_, p, ray, hit);
    if (tests) *tests += n;
    return any;
  }

  bool ray_occluded(const Ray& ray, uint32_t self, uint64_t* tests) const override {
    const uint32_t n = scene_.prim_count();
    for (uint32_t p = 0; p < n; ++p) {
      if (occludes(scene_, p, ray, self)) {
        if (tests) *tests += p + 1;
        return true;
      }
    }
    if (tests) *tests += n;
    return false;
  }

 private:
  const Scene& scene_;
};

}  // namespace

std::unique_ptr<Accel> make_brute_force_accel(const Scene& scene, const std::string& chosen_by) {
  return std::make_unique<BruteForce>(scene, chosen_by);
}

}  // namespace ct
