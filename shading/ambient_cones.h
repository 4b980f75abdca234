// Ambient light by very broad cones (the paper: "firing very broad rays from each surface
// and using simple lighting models to prevent an infinite regress"). The hemisphere
// around the shading normal is cut into N cells of equal cosine-weighted solid angle, so
// that each cone weighs 1/N of the irradiance:
//
//   the cap      polar angles [0, c] with sin^2 c = 1/N: one cone around the normal, half
//                angle c (it is its cell);
//   the ring     polar angles [c, 90 deg] cut into N - 1 equal sectors: one cone per
//                sector, its axis at the sector's middle azimuth and at the polar angle
//                that halves the sector's weight (sin^2 = (1 + 1/N) / 2), tilted up until
//                its rim clears the horizon; its half angle gives the cone the sector's
//                solid angle (1 - cos a = cos c / (N - 1)).
//
// The cones tile the hemisphere in measure, not in shape: neighbouring cones overlap a
// little, and the corners of the sectors fall outside every cone. N = 6: the cap 24.1
// degrees, the ring's cones 35.2 degrees at 49.8 from the normal.
//
// Each cone starts as a shadow cone does (shadow_cones.h): a frustum from the part of the
// footprint the hit covers seen along the cone's axis, from where that start disk leaves
// the tangent plane, and it ends at the ambient distance (shading/ambient.h). The
// radiance through a cone is the ambient colour times what its occluders let through
// (composite_transmittance) plus, for what they hide, their occluder_radiance averaged
// by their visible weights.
#pragma once

#include <vector>

#include "core/geometry/cone_hit.h"
#include "core/scene.h"
#include "shading/cone_tracer.h"
#include "shading/render_counters.h"
#include "shading/render_options.h"

namespace ct {

// One cone of the layout, in the frame whose w is the normal.
struct AmbientCone {
  Vec3 axis;          // unit
  double tan_a = 0;   // of the half angle
  double weight = 0;  // its cell's share of the cosine-weighted hemisphere
};

// The layout above for n >= 2 cones.
std::vector<AmbientCone> ambient_cone_layout(int n);

// What every ambient cone of a render shares.
struct AmbientConeSetup {
  AmbientConeSetup(const Scene& scene, const ConeTracer& tracer, const RenderOptions& o);
  const Scene& scene;
  const ConeTracer& tracer;
  const RenderOptions& o;
  std::vector<AmbientCone> layout;
  double distance = 1;  // ambient_distance
};

// The cosine-weighted mean radiance arriving at `hit` (its normal faces the viewer;
// `view`: unit, toward the viewer), without kd x albedo.
Vec3 ambient_by_cones(const AmbientConeSetup& setup, const ConeHit& hit, const Vec3& view, ConeScratch& scratch,
                      RenderCounters& counters);

}  // namespace ct
