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

std::unique_ptr<Accel> make_accel(AccelKind kind, const Scene& scene, const CullingHints& hints) {
  // A handful of primitives: testing them all is as fast as any traversal (six_spheres at
  // 1024x1024: 0.156 s brute force, 0.147 s fat rays, BENCHMARKS.md) and needs no build.
  if (kind == AccelKind::automatic && scene.prim_count() <= 16) kind = AccelKind::brute;
  if (kind == AccelKind::brute) return make_brute_force_accel(scene);
  return make_embree_accel(kind, scene, hints);
}

}  // namespace ct
