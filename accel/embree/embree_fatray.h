// Fat rays: culling for one family of cones that share an apex and a spread (every
// primary cone of a pinhole camera). A cone of the family can touch a primitive only if its
// axis passes within rho of it, rho being the family's cone radius at the primitive's
// farthest point from the apex. So each primitive is fattened by its rho, and one Embree
// ray along the cone's axis finds every fattened primitive it pierces:
//  - polygons as prisms (FatPrism) of which Embree holds the quads the apex sees, whose
//    hits a filter records and rejects, so that Embree keeps traversing to the ray's end;
//  - spheres as user geometry: the box grown by rho in the BVH, then the axis against the
//    sphere of radius r + rho, in double.
// Measured on SPD (BENCHMARKS.md), this hands 1.00-1.36 candidates per touched primitive to
// the in/out test.
// Each primitive is handed over once per cone however often the ray crosses it.
#pragma once

#include <cstdint>
#include <vector>

#include "accel/accel.h"
#include "core/scene.h"

struct RTCSceneTy;

namespace ct {

class FatRayCuller {
 public:
  FatRayCuller(const Scene& scene, const Vec3& apex, double tan_spread);
  ~FatRayCuller();
  FatRayCuller(const FatRayCuller&) = delete;
  FatRayCuller& operator=(const FatRayCuller&) = delete;

  // True when the cone belongs to the family the primitives were fattened for.
  bool serves(const ConeFrame& cone) const;
  // Every finite primitive whose fattened solid the cone's axis pierces between the apex
  // and the cone's far depth: a superset of those the cone may touch (planes are the
  // caller's).
  void candidates(const ConeFrame& cone, const CandidateSink& sink) const;
  // The same for n <= kPacket cones at once (each served), into found[0 .. n), each in
  // primitive order.
  static constexpr int kPacket = 8;
  void candidates(const ConeFrame* cones, int n, std::vector<uint32_t>* found) const;

  double build_seconds() const { return build_s_; }
  size_t prism_quad_count() const { return prism_prim_.size(); }

  // Used by the Embree callbacks.
  const Scene& scene() const { return scene_; }
  const Vec3& apex() const { return apex_; }
  // The family's cone radius over a sphere, grown for rounding (see the constructor).
  double sphere_rho(const Sphere& s) const;
  const Box3& sphere_box(uint32_t i) const { return sphere_boxes_[i]; }
  uint32_t prim_of_prism_quad(uint32_t t) const { return prism_prim_[t]; }

 private:
  // The prisms' float corners and the quads Embree holds (four corner indices each).
  struct PrismQuads {
    std::vector<float> verts;
    std::vector<uint32_t> quads;
  };
  // The build's steps: spheres as user geometry over their grown boxes; each polygon's
  // prism (its quads the apex sees, or the polygon in always_); the quads as one geometry.
  void attach_spheres(RTCSceneTy* s);
  void add_prism(uint32_t polygon, PrismQuads& out);
  void attach_prisms(RTCSceneTy* s, const PrismQuads& prisms);
  double rho_at(double distance) const;
  static float axis_tfar(const ConeFrame& cone);  // the far depth, rounded up to float

  const Scene& scene_;
  Vec3 apex_;
  double tan_spread_;
  double origin_slack_;
  std::vector<Box3> sphere_boxes_;    // grown boxes, during the build only
  std::vector<uint32_t> prism_prim_;  // Embree quad -> primitive
  std::vector<uint32_t> always_;      // polygons whose prism holds the apex: every cone's
  RTCSceneTy* rtc_scene_ = nullptr;
  double build_s_ = 0;
};

}  // namespace ct
