#include "accel/accel.h"

#include <stdexcept>

namespace ct {

const char* accel_name(AccelKind k) {
  switch (k) {
    case AccelKind::brute: return "brute";
    case AccelKind::embree_box: return "embree-box";
    case AccelKind::embree_fatray: return "embree-fatray";
    case AccelKind::automatic: return "auto";
  }
  return "?";
}

AccelKind choose_accel(const Scene& scene) {
  // Measured on the SPD scenes (BENCHMARKS.md): fat rays win for primary cones whenever
  // there is more than a handful of primitives; brute force wins below that.
  return scene.prim_count() <= 16 ? AccelKind::brute : AccelKind::embree_fatray;
}

std::unique_ptr<Accel> make_accel(AccelKind kind, const Scene& scene, const CullingHints& hints) {
  if (kind == AccelKind::automatic) kind = choose_accel(scene);
  if (kind == AccelKind::brute) return make_brute_force_accel(scene);
  return make_embree_accel(kind, scene, hints);
}

}  // namespace ct
