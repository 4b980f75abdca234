// Rays through Embree: convex polygons as Embree's built-in triangles (float, fast),
// spheres and non-convex polygons as user geometry intersected in double by our own
// kernels, infinite planes tested outside the BVH. The winning triangle's polygon is
// re-intersected in double for the shading point.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/geometry/ray_intersect.h"
#include "core/scene.h"

struct RTCSceneTy;

namespace ct {

struct UserPrimTable;

class EmbreeRayScene {
 public:
  // float_triangles: convex polygons as Embree's float triangles (faster); otherwise every
  // polygon is exact user geometry and the answers equal brute force's.
  EmbreeRayScene(const Scene& scene, bool float_triangles);
  ~EmbreeRayScene();
  EmbreeRayScene(const EmbreeRayScene&) = delete;
  EmbreeRayScene& operator=(const EmbreeRayScene&) = delete;

  // Both add to *tests (if given) the primitive tests they ran: the exact tests Embree's
  // traversal asked of the user geometry, and the infinite planes. Embree's own float
  // triangles (--ray-precision float) are tested inside Embree, uncounted.
  bool closest(const Ray& ray, RayHit* hit, uint64_t* tests = nullptr) const;
  bool occluded(const Ray& ray, uint32_t self, uint64_t* tests = nullptr) const;

  double build_seconds() const { return build_s_; }
  size_t triangle_count() const { return tri_prim_.size(); }
  size_t user_count() const;

  // Used by the Embree callbacks.
  const Scene& scene() const { return scene_; }
  uint32_t prim_of_triangle(uint32_t tri) const { return tri_prim_[tri]; }

 private:
  const Scene& scene_;
  RTCSceneTy* rtc_scene_ = nullptr;
  unsigned tri_geom_ = ~0u, user_geom_ = ~0u;
  std::unique_ptr<UserPrimTable> user_;
  std::vector<uint32_t> tri_prim_;  // triangle -> polygon's prim id
  double build_s_ = 0;
};

}  // namespace ct
