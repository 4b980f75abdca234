// What a render counts, summed over its threads: the work of each cone kind (ConeCounters,
// DESIGN.md's definitions), rays, and what the hit lists merged and skipped.
#pragma once

#include <cstdint>

#include "core/geometry/cone_hit.h"

namespace ct {

struct RenderCounters {
  ConeCounters cones[static_cast<int>(ConeKind::count)];
  uint64_t primary_rays = 0, shadow_rays = 0, ray_tests = 0, ray_hits = 0;
  uint64_t hitlist_overflows = 0, behind_list_end = 0, merged_hits = 0, surface_merged_hits = 0;
  uint64_t hidden_back_facets = 0, depth_first_repeats = 0;
  uint64_t shadows_facing_away = 0, shadow_empty_culls = 0, shadow_cones_clear = 0;
  uint64_t shadow_cones_matched = 0;
  uint64_t ambient_rays = 0, ambient_empty_culls = 0, ambient_cones_clear = 0;
  uint64_t bounce_rays = 0, reflections_below_contribution = 0, reflections_at_depth_limit = 0;
  uint64_t reflections_converging = 0;
  uint64_t refractions_below_contribution = 0, refractions_at_depth_limit = 0, refractions_converging = 0;
  uint64_t total_internal_reflections = 0, secondary_over_budget = 0;
  RenderCounters& operator+=(const RenderCounters& o);
  ConeCounters total() const;
  ConeCounters& of(ConeKind k) { return cones[static_cast<int>(k)]; }
  const ConeCounters& of(ConeKind k) const { return cones[static_cast<int>(k)]; }
};

// The stats JSON's counters.rays.
inline constexpr Counter<RenderCounters> kRayCounters[] = {
    {"primary", "primary rays", &RenderCounters::primary_rays, "primary rays traced (ray mode)"},
    {"shadow", "shadow rays", &RenderCounters::shadow_rays, "shadow rays traced"},
    {"ambient", "ambient rays", &RenderCounters::ambient_rays, "ambient rays traced (ray mode, --ambient cones)"},
    {"bounce", "bounce rays", &RenderCounters::bounce_rays,
     "reflected and refracted rays traced (ray mode, --bounces)"},
    {"tests", "ray tests", &RenderCounters::ray_tests,
     "ray-primitive intersection tests, primary, shadow, ambient and bounce: every test brute force runs, or those "
     "Embree's traversal asks of the exact primitives (all of them under --ray-precision exact; Embree's own float "
     "triangles are not counted)"},
    {"hits", "hit", &RenderCounters::ray_hits, "primary rays that hit a primitive"}};

// What the hit lists merged and skipped (the stats JSON's counters, beside the cones').
inline constexpr Counter<RenderCounters> kHitListCounters[] = {
    {"hitlist_overflows", "hit-list overflows", &RenderCounters::hitlist_overflows,
     "cones with more hits than K, or with candidates skipped behind_list_end"},
    {"behind_list_end", "candidates behind a full list", &RenderCounters::behind_list_end,
     "candidates skipped behind K nearer standalone hits"},
    {"merged_hits", "merged hits", &RenderCounters::merged_hits, "coplanar abutting hits merged into one"},
    {"surface_merged_hits", "surface-merged hits", &RenderCounters::surface_merged_hits,
     "facets merged into another hit of their cylinder"},
    {"hidden_back_facets", "hidden back facets", &RenderCounters::hidden_back_facets,
     "candidates skipped as back facets their own cylinder hides"},
    {"depth_first_repeats", "depth-first repeats", &RenderCounters::depth_first_repeats,
     "cones whose depth-first culling had to run again over the whole depth"},
    {"secondary_over_budget", "secondary cones over the budget", &RenderCounters::secondary_over_budget,
     "hits whose reflected and refracted cones were not traced: their primary cone had traced its 512 "
     "(core/limits.h) already"}};

// What shadows skipped (the stats JSON's counters.shadows); the cones traced are
// counters.by_kind.shadow, the rays counters.rays.shadow.
inline constexpr Counter<RenderCounters> kShadowCounters[] = {
    {"facing_away", "lights facing away", &RenderCounters::shadows_facing_away,
     "shading points whose surface faces away from a light that casts shadows: nothing traced"},
    {"empty_culls", "empty shadow culls", &RenderCounters::shadow_empty_culls,
     "shadow cones whose culling found no candidate"},
    {"clear", "clear shadow cones", &RenderCounters::shadow_cones_clear,
     "shadow cones with no occluder in them (empty culls included)"},
    {"matched", "re-traced shadow cones", &RenderCounters::shadow_cones_matched,
     "shadow cones toward spherical lights traced again from the start disk matched at their nearest occluder "
     "(counted in by_kind.shadow too)"}};

// What ambient cones found (the stats JSON's counters.ambient); the cones traced are
// counters.by_kind.ambient, the rays counters.rays.ambient. None where --ambient is off or
// the scene's ambient colour is black.
inline constexpr Counter<RenderCounters> kAmbientCounters[] = {
    {"empty_culls", "empty ambient culls", &RenderCounters::ambient_empty_culls,
     "ambient cones whose culling found no candidate"},
    {"clear", "clear ambient cones", &RenderCounters::ambient_cones_clear,
     "ambient cones with no occluder within the ambient distance (empty culls included)"}};

// What mirror reflections skipped (the stats JSON's counters.reflections); the cones
// traced are counters.by_kind.reflection, the rays counters.rays.bounce.
inline constexpr Counter<RenderCounters> kReflectionCounters[] = {
    {"below_contribution", "reflections below --min-contribution", &RenderCounters::reflections_below_contribution,
     "reflective hits where the product of the reflectances along the path falls below --min-contribution: not "
     "followed"},
    {"at_depth_limit", "reflections past --bounces", &RenderCounters::reflections_at_depth_limit,
     "reflective hits already --bounces reflections deep: not followed"},
    {"converging", "converging reflected cones", &RenderCounters::reflections_converging,
     "reflected cones that converge (concave mirrors), traced as parallel beams of their width for now"}};

// What transmission skipped (the stats JSON's counters.refractions); the cones traced are
// counters.by_kind.refraction, the rays counters.rays.bounce.
inline constexpr Counter<RenderCounters> kRefractionCounters[] = {
    {"below_contribution", "refractions below --min-contribution", &RenderCounters::refractions_below_contribution,
     "transmissive hits where the path's weight through them falls below --min-contribution: not followed"},
    {"at_depth_limit", "refractions past --bounces", &RenderCounters::refractions_at_depth_limit,
     "transmissive hits already --bounces deep: not followed"},
    {"converging", "converging refracted cones", &RenderCounters::refractions_converging,
     "refracted cones that converge (into a glass ball), traced as parallel beams of their width for now"},
    {"total_internal", "total internal reflections", &RenderCounters::total_internal_reflections,
     "transmissive hits past the critical angle: all of the transmittance reflected"}};

}  // namespace ct
