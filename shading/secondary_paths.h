// Which secondary cones (or rays) a hit sends on, the same rule in cone and ray mode so that
// both trace the same paths: how the surface splits the light between its mirror reflection
// and its transmission (Fresnel), which medium the path is in, and whether each part is
// followed (the path is less than --bounces deep and the product of the weights along it
// stays at or above --min-contribution).
#pragma once

#include <cmath>
#include <cstdint>

#include "core/geometry/cone_optics.h"
#include "core/scene.h"
#include "shading/render_counters.h"
#include "shading/render_options.h"

namespace ct {

// Where a path travels: in air (index 1), or inside a transmissive material, entered
// through one of its surfaces and left through the next surface of that material met
// (closed objects; one level of nesting: a path leaving a material returns to air).
struct Medium {
  static constexpr uint32_t kAir = UINT32_MAX;
  uint32_t material = kAir;
  double ior = 1;
  bool inside(uint32_t m) const { return material == m; }
};

// Where a cone or ray is along its path: how many secondary cones deep, the product of
// their weights so far, and the medium it travels in. In cone mode the weight also carries
// each hit's share of the cone that found it (share()), so that --min-contribution bounds
// what a hit adds to the pixel: a reflected cone's list may hold up to K hits, each of
// which would otherwise branch again (a sphereflake's mirrors, K^bounces). A ray is
// followed whole (ray mode: the product of the reflectances and transmittances alone).
struct PathState {
  int depth = 0;
  double weight = 1;
  Medium medium;
};

// `path` for a hit that takes `fraction` of its cone.
inline PathState share(const PathState& path, double fraction) {
  return {path.depth, path.weight * fraction, path.medium};
}

// What a hit passes on: the weight of its mirror reflection (the material's `reflect` plus
// the Fresnel share of its transmittance, all of it past the critical angle), the weight
// of its transmission (the rest of the transmittance), the indices either side of the
// surface, and the medium beyond it.
struct SurfaceSplit {
  double reflect = 0, transmit = 0;
  double n_in = 1, n_out = 1;
  Medium beyond;
  bool total_internal = false;
};

// `cos_in`: |cos| of the incidence angle; `material`: the hit's material index.
inline SurfaceSplit split_at_surface(const Material& m, uint32_t material, double cos_in, const Medium& medium) {
  SurfaceSplit s;
  s.reflect = m.reflect;
  if (!(m.transmittance > 0)) return s;
  s.n_in = medium.ior;
  if (medium.inside(material)) {
    s.n_out = 1;  // leaving it, into air
  } else {
    s.n_out = m.ior;
    s.beyond = {material, m.ior};
  }
  const double f = fresnel_dielectric(cos_in, s.n_in, s.n_out);
  s.total_internal = !(f < 1);
  s.reflect += m.transmittance * f;
  s.transmit = s.total_internal ? 0 : m.transmittance * (1 - f);
  return s;
}

// What a secondary path skipped, by kind (counters.reflections, counters.refractions).
struct PathLimits {
  uint64_t RenderCounters::*at_depth_limit;
  uint64_t RenderCounters::*below_contribution;
};
inline constexpr PathLimits kReflectionLimits{&RenderCounters::reflections_at_depth_limit,
                                              &RenderCounters::reflections_below_contribution};
inline constexpr PathLimits kRefractionLimits{&RenderCounters::refractions_at_depth_limit,
                                              &RenderCounters::refractions_below_contribution};

// The path's weight past a secondary cone of weight `share` (`weight` times `share`), or 0
// where it is not followed (counted when a limit stops it).
inline double secondary_path(double share, const RenderOptions& o, int depth, double weight, const PathLimits& limits,
                             RenderCounters& counters) {
  if (!(share > 0) || o.bounces == 0) return 0;
  if (depth >= o.bounces) {
    ++(counters.*limits.at_depth_limit);
    return 0;
  }
  const double path = weight * share;
  if (path < o.min_contribution) {
    ++(counters.*limits.below_contribution);
    return 0;
  }
  return path;
}

// What a hit sends on, as both modes decide it: the surface's split and the path's weight
// past each part (0 where it is not followed; the limits that stop it counted, and total
// internal reflection where something is followed).
struct SecondaryPaths {
  SurfaceSplit split;
  double reflected = 0, refracted = 0;
  int count() const { return (reflected > 0) + (refracted > 0); }
};

// `material`: the hit's material index; `cos_in`: |cos| of the incidence angle.
inline SecondaryPaths secondary_paths(const Material& m, uint32_t material, double cos_in, const PathState& path,
                                      const RenderOptions& o, RenderCounters& counters) {
  SecondaryPaths p;
  if (!(m.reflect > 0) && m.opaque()) return p;
  p.split = split_at_surface(m, material, cos_in, path.medium);
  p.reflected = secondary_path(p.split.reflect, o, path.depth, path.weight, kReflectionLimits, counters);
  p.refracted = secondary_path(p.split.transmit, o, path.depth, path.weight, kRefractionLimits, counters);
  if (p.count() > 0 && p.split.total_internal) ++counters.total_internal_reflections;
  return p;
}

// A sphere's curvature as the beam along `dir` meets it at `point`: convex (positive) from
// outside, concave from inside.
inline double sphere_curvature(const Sphere& s, const Vec3& point, const Vec3& dir) {
  return (dot(dir, point - s.center) < 0 ? 1.0 : -1.0) / s.radius;
}

}  // namespace ct
