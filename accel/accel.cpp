#include "accel/accel.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace ct {

double median_polygon_fattening(const Scene& scene, const CullingHints& hints) {
  std::vector<double> f;
  f.reserve(scene.polygons.size());
  for (const Polygon& p : scene.polygons)
    if (p.bound_radius > 0)
      f.push_back(hints.primary_tan_spread * length(p.bound_center - hints.eye) / p.bound_radius);
  if (f.empty()) return 0;
  std::nth_element(f.begin(), f.begin() + f.size() / 2, f.end());
  return f[f.size() / 2];
}

AccelChoice choose_accel(const Scene& scene, const CullingHints& hints) {
  // A handful of primitives: testing them all is as fast as any traversal (six_spheres at
  // 1024x1024: 0.156 s brute force, 0.147 s fat rays, BENCHMARKS.md) and needs no build.
  if (scene.prim_count() <= 16) return {AccelKind::brute, "at most 16 primitives"};
  // Fat rays beat the cone BVH on every SPD scene and sphereflake at 257x257 and finer
  // (1.01x on tree to 1.64x on mount), but not in thumbnails of mesh scenes, where the cone
  // is wider than most polygons: each prism is then mostly fat, the axis crosses dozens of
  // them, and the cone BVH was up to 1.45x faster (tree at 33x33). Measured on SPD
  // (BENCHMARKS.md), above a median fattening of 1.5 the cone BVH was never more than 1%
  // slower (tree at 257x257); at or below it, fat rays were faster or within 2%, except
  // tetra at 65x65 and 129x129 and rings at 33x33, where the cone BVH was 1.06-1.19x
  // faster: the threshold errs towards fat rays. Spheres fatten cheaply (one test each):
  // scenes of mostly spheres keep fat rays.
  constexpr double kBoxAboveFattening = 1.5;
  const bool mostly_polygons = 2 * scene.polygons.size() >= scene.prim_count();
  const double f = median_polygon_fattening(scene, hints);
  char why[160];
  if (mostly_polygons && f > kBoxAboveFattening) {
    std::snprintf(why, sizeof why, "median polygon fattening %.2f > %.1f", f, kBoxAboveFattening);
    return {AccelKind::embree_box, why};
  }
  if (mostly_polygons) std::snprintf(why, sizeof why, "median polygon fattening %.2f <= %.1f", f, kBoxAboveFattening);
  else
    std::snprintf(why, sizeof why, "mostly spheres and planes");
  return {AccelKind::embree_fatray, why};
}

uint64_t accel_memory_estimate(AccelKind kind, const Scene& scene) {
  if (kind == AccelKind::brute) return 0;  // brute force keeps nothing of its own
  const uint64_t spheres = scene.spheres.size(), polygons = scene.polygons.size();
  uint64_t per_prim_total = 330 * (spheres + polygons);  // the cone BVH (and the shadow-ray scene)
  if (kind == AccelKind::embree_fatray) per_prim_total += 100 * spheres + 420 * polygons;  // fat-ray scene
  constexpr uint64_t kFixed = uint64_t{4} << 20;
  return kFixed + per_prim_total * 3 / 2;  // the build's temporaries on top of the result
}

std::unique_ptr<Accel> make_accel(AccelKind kind, const Scene& scene, const CullingHints& hints) {
  std::string why;
  if (kind == AccelKind::automatic) {
    AccelChoice c = choose_accel(scene, hints);
    kind = c.kind;
    why = "chosen by auto: " + c.why;
  }
  if (kind == AccelKind::brute) return make_brute_force_accel(scene, why);
  return make_embree_accel(kind, scene, hints, why);
}

}  // namespace ct
