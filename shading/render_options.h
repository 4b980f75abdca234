// What a render is asked to do: the mode, every speed-for-accuracy trade (each a CLI
// option, reported in the stats JSON's settings) and how to stop it.
#pragma once

#include <atomic>

#include "accel/warnock.h"
#include "core/camera.h"
#include "core/coverage/coverage.h"
#include "core/enum_names.h"
#include "shading/composite.h"

namespace ct {

enum class RenderMode { cone, ray, hybrid };
inline constexpr EnumName<RenderMode> kRenderModeNames[] = {
    {RenderMode::cone, "cone", "one cone per pixel"},
    {RenderMode::ray, "ray", "--spp rays over each pixel's cone"},
    {RenderMode::hybrid, "hybrid",
     "one cone per pixel, then rays in the pixels its indicators mark as unsure, as many as --target-error needs "
     "(shading/hybrid.h)"}};
constexpr std::span<const EnumName<RenderMode>> enum_names(RenderMode) { return kRenderModeNames; }

// How cone mode shadows each hit (ray mode always traces rays).
enum class ShadowMethod { cone, ray };
inline constexpr EnumName<ShadowMethod> kShadowMethodNames[] = {
    {ShadowMethod::cone, "cone", "one cone per hit and light, from the footprint: fuzzy and anti-aliased"},
    {ShadowMethod::ray, "ray", "--shadow-rays rays per hit and light from the representative point"}};
constexpr std::span<const EnumName<ShadowMethod>> enum_names(ShadowMethod) { return kShadowMethodNames; }

// How cone mode visits the pixels. Both give the same image (test_warnock); only the time
// differs, so `automatic` picks by scene statistics (shading/driver_choice.h).
enum class Driver { automatic, pixels, warnock };
inline constexpr EnumName<Driver> kDriverNames[] = {
    {Driver::automatic, "auto", "one of them, chosen by how long the candidate lists each would hand a pixel are"},
    {Driver::pixels, "pixel", "each pixel's cone culled on its own"},
    {Driver::warnock, "warnock", "Warnock screen subdivision: block cones prune the candidate lists"}};
constexpr std::span<const EnumName<Driver>> enum_names(Driver) { return kDriverNames; }

// Ambient light (shading/ambient.h): the scene's "ambient" colour, reaching each point
// unoccluded or through a few broad cones (ray mode: cosine-weighted rays).
enum class AmbientMethod { off, constant, cones };
inline constexpr EnumName<AmbientMethod> kAmbientMethodNames[] = {
    {AmbientMethod::off, "off", "no ambient light"},
    {AmbientMethod::constant, "constant", "kd x albedo x the ambient colour, nothing occludes it"},
    {AmbientMethod::cones, "cones",
     "--ambient-cones broad cones per hit over the hemisphere (ray mode: --ambient-rays cosine-weighted rays), "
     "occluded within --ambient-distance"}};
constexpr std::span<const EnumName<AmbientMethod>> enum_names(AmbientMethod) { return kAmbientMethodNames; }

struct RenderOptions {
  RenderMode mode = RenderMode::cone;
  CoverageMethod coverage = CoverageMethod::exact;
  CompositeMethod composite = CompositeMethod::mask;
  Footprint footprint = Footprint::paper;
  // K closest hits kept per cone. 32: on the seven SPD scenes at 128x128 against ray mode at
  // 1,024 spp, K = 8 left 1.4 to 16 times the error of K = 32 (mount 0.255 against 0.016,
  // teapot 0.093 against 0.0125, tree 0.117 against 0.050) for 0.61 to 0.96 of its time.
  int hitlist = 32;
  // K for shadow and ambient cones, which shade none of their hits: only their transmittance
  // counts, and occluders dropped past K would let light through.
  int shadow_hitlist = 32;
  int spp = 1;  // rays per pixel in ray mode (1: the centre ray)
  // Hybrid mode (shading/hybrid.h): the relative RMSE the refinement aims at, and the most
  // rays one pixel may take.
  double target_error = 0.01;
  int hybrid_max_spp = 256;
  int threads = 0;  // 0: every core
  int width = 0;    // 0: the scene's resolution
  int height = 0;
  bool phong_clamp = true;     // clamp highlights by the normal spread inside the footprint
  bool occlusion_cull = true;  // skip candidates hidden behind the hits found so far (exact)
  bool depth_first = true;     // cull up to the previous cone's settled depth first (exact)
  bool packets = true;         // neighbouring pixels' fat rays as one packet (same image)
  bool shadows = true;
  ShadowMethod shadow_method = ShadowMethod::cone;
  int shadow_rays = 1;  // per hit and spherical light (points and directions: 1)
  // Secondary cones followed per path (shading/secondary_paths.h): 0, none (the default
  // while a cone reflected off geometry finer than its footprint costs what it does);
  // otherwise up to this many reflected and refracted cones (ray mode: bounce_rays rays
  // over each one's widening), no deeper where the product of the weights along the path
  // (in cone mode times each hit's share of its cone) falls below min_contribution.
  int bounces = 0;
  int bounce_rays = 1;
  double min_contribution = 0.01;
  AmbientMethod ambient = AmbientMethod::off;
  int ambient_cones = 6;        // per hit, cone mode (shading/ambient_cones.h)
  int ambient_rays = 16;        // per hit, ray mode
  double ambient_distance = 0;  // occluders farther do not count; 0: ambient_distance()'s default
  // Tessellated cylinders as objects: the facets of one that face the apex the same way are
  // one hit, and back facets that only its own front could show are skipped.
  bool surface_merge = true;
  int tile_size = 16;
  Driver driver = Driver::automatic;  // cone and hybrid mode (ray mode renders per pixel)
  WarnockOptions warnock_options;
  // Keep every pixel's deep samples (RenderResult::deep): one per visible hit-list entry.
  // Cone mode only: ray mode keeps no hit list, its pixels would come out without samples.
  bool deep = false;
  // Set (by the CLI's signal handler) to stop: tiles not yet started are skipped, so the
  // film holds the finished ones (RenderResult::pixels_done). Null: never stops.
  const std::atomic<bool>* cancel = nullptr;
};

inline bool cancelled(const RenderOptions& o) { return o.cancel && o.cancel->load(std::memory_order_relaxed); }

}  // namespace ct
