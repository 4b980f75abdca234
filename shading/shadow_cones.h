// Shadows by cones (the paper's fuzzy shadows): one cone from each hit toward each light,
// whose occluders' coverage, composited as hit lists are, is the part of the light they
// hide. The cone starts from the primary cone's footprint on the surface, not from a
// point, so that a shadow edge inside one pixel comes out partial, not stepped:
//
//   the start disk   the part of the footprint the hit covers (its coverage of the primary
//                    cone), seen from the light: radius f sqrt(c cos(l) / cos(v)) for a
//                    footprint radius f, coverage c, and the angles of the light and the
//                    viewer to the geometric normal (both cosines at least 0.05). The area
//                    is exact, the shape a disk.
//   the light disk   where the cone from the point that just encloses the light's sphere
//                    crosses the light's centre: radius R / cos(a), sin a = R / d; 0 for
//                    point and directional lights (these as a point far away).
//   the cone         the frustum between the two disks, extended to its apex: behind the
//                    point when the light's disk is the larger (it widens toward the
//                    light), beyond the light when the footprint is (it narrows).
//   its depth range  from where the frustum's start leaves the surface's tangent plane
//                    (r0 tan(l) beyond the point, plus the shadow-ray offset) to the
//                    light's near side. Occluders nearer to the surface than that are not
//                    seen: a contact shadow within one footprint of its contact.
//
// An occluder halfway weighs what the frustum's cross-section there says: the exact mean
// over the footprint's points of their light's visibility is a convolution of the two
// disks; the cone gives it at both ends and a sharper profile in between.
#pragma once

#include "core/cone.h"
#include "core/geometry/cone_hit.h"
#include "shading/cone_tracer.h"
#include "shading/phong.h"
#include "shading/render_counters.h"
#include "shading/render_options.h"
#include "shading/shadow_rays.h"

namespace ct {

// Where a shadow cone starts (see above).
struct ShadowStart {
  Vec3 point;
  Vec3 normal;  // the surface's geometric normal, on the viewer's side, unit
  Vec3 view;    // unit, toward the viewer
  double footprint = 0;
  double coverage = 1;
};

enum class ShadowShape { cone, ray, unoccludable };

struct ShadowCone {
  ConeFrame frame;
  double footprint_radius = 0;  // the start disk's, from the footprint (see above)
  double light_disk = 0;        // the light disk's radius (0: a point)
  double length = 0;            // from the point to the light's centre (or the far point)
  double start_depth = 0;       // the point's depth from the apex
  bool widens = true;           // the apex lies behind the point
};

// The shadow cone toward a light of radius `light_radius` seen as `s` (a directional
// light as a point `far` away), from the footprint's disk or, given, a start disk of
// radius `start_radius`. `ray` where the cone would be thinner than a ray can tell apart
// (tan of its half angle below 1e-10); `unoccludable` where its depth range is empty.
ShadowShape shadow_cone(const ShadowStart& start, const LightSample& s, double light_radius, double far,
                        ShadowCone* out, double start_radius = -1);

// The start radius whose frustum has, at axial depth `depth` of `cone`, the radius of the
// convolution of the footprint's disk and the light's there (root sum of squares).
double matched_start_radius(const ShadowCone& cone, double depth);

// A shadow cone's scratch: the cone's, and the candidates a second cone reuses.
struct ShadowScratch {
  ConeScratch cone;
  std::vector<uint32_t> candidates;
};

// What every shadow cone of a render shares.
struct ShadowConeSetup {
  ShadowConeSetup(const Scene& scene, const ConeTracer& tracer, const RenderOptions& o);
  const Scene& scene;
  const ConeTracer& tracer;
  const RenderOptions& o;
  Vec3 center;                         // of the finite primitives' bounds
  double extent = 1;                   // their diagonal (at least 1)
  const Scene* see_through = nullptr;  // the scene when some material is transmissive (ShadowRays)
};

class ShadowCones final : public LightVisibility {
 public:
  // `view`: unit, from the hit toward the primary cone's apex.
  ShadowCones(const ShadowConeSetup& setup, const ConeHit& hit, const Vec3& view, ShadowScratch& scratch,
              RenderCounters& counters);

  double visibility(const Light& light, const LightSample& s) const override;
  // Some light's visibility so far lay strictly between 0 and 1 (hybrid mode's penumbra).
  bool saw_part_of_a_light() const { return saw_part_; }
  void faces_away(const Light& light) const override {
    if (setup_.o.shadows && light.casts_shadows) ++counters_.shadows_facing_away;
  }

 private:
  const ShadowConeSetup& setup_;
  const ConeHit& hit_;
  ShadowStart start_;
  ShadowScratch& scratch_;
  RenderCounters& counters_;
  ShadowRays ray_;  // where a cone degenerates to a ray
  mutable bool saw_part_ = false;
  double visibility_of(const Light& light, const LightSample& s) const;
};

}  // namespace ct
