// Cone mode for runs of pixels: each pixel's primary cone goes through ConeTracer's stages
// (gather, test front to back, cut off, build the hit list), then its hits are shaded at
// their representative points and composited front to back over the background. A hit
// on a mirror traces its reflected cone, a hit on glass its reflected and refracted cones
// (core/geometry/cone_optics.h), through the same stages, and composites what they see,
// to RenderOptions::bounces deep.
// Depth-first culling and fat-ray packets reuse what the pixels before settled, as the
// tile loop hands it on (PixelRun, RenderScratch).
#pragma once

#include <span>

#include "shading/ambient_cones.h"
#include "shading/cone_tracer.h"
#include "shading/pixel_renderer.h"
#include "shading/secondary_paths.h"
#include "shading/shadow_cones.h"

namespace ct {

class ConeRenderer final : public PixelRenderer {
 public:
  explicit ConeRenderer(const RenderSetup& setup);

  void render_run(const PixelRun& run, RenderScratch& scratch, RenderCounters& counters, PixelResult* out,
                  PixelTrace* traces) const override;
  // A pixel that no primitive can reach: background, no cone traced.
  PixelResult background() const;

 private:
  // One pixel's primary cone through every stage. render_cone and composite are inlined
  // into render_run, as ConeTracer's stages are into trace (cone_tracer.h says why).
  [[gnu::always_inline]] inline PixelResult render_cone(int x, const Cone& cone, const ConeFrame& frame,
                                                        const CandidateSource& source, double first_depth,
                                                        RenderScratch& s, RenderCounters& counters,
                                                        PixelTrace* trace) const;
  // Where the first culling pass of the run's pixel x stops: its left neighbour's settled
  // depth, grown by a margin; INFINITY when there is none.
  double depth_from_left(const PixelRun& run, int x, const RenderScratch& s) const;
  // The same from the pixel above, when the run below_previous; `fallback` otherwise.
  double depth_from_above(const PixelRun& run, int x, const RenderScratch& s, double fallback) const;
  // Culls the packet of pixels from x (to the next multiple of kConeBatch or the run's
  // end); packet.n = 0 when the accelerator could not cull them as a packet.
  void cull_packet(const PixelRun& run, int x, RenderScratch& s) const;
  // Shades each visible hit of the list and composites them over the background.
  [[gnu::always_inline]] inline void composite(const HitList& hits, const Cone& cone, RenderScratch& s,
                                               RenderCounters& counters, PixelResult& px, PixelTrace* trace) const;
  // The colour a hit sends back along `toward` (unit, from the hit to where the cone came
  // from), reached by a cone whose signed rate (tan of its half angle) is `rate` there, at
  // `path` along its path.
  Vec3 shade(const ConeHit& h, const Vec3& toward, double rate, const PathState& path, RenderScratch& s,
             RenderCounters& counters) const;
  // What the hit's mirror reflection and, for a transmissive material, its refraction add
  // (shading/secondary_paths.h decides which are followed, and counts the rest).
  Vec3 secondary(const ConeHit& h, const Material& m, const Vec3& toward, double rate, const PathState& path,
                 RenderScratch& s, RenderCounters& counters) const;
  // What the beam leaving hit `h` sees (the background where it meets nothing), traced as a
  // cone of `kind` at `next` along the path.
  Vec3 follow_beam(Beam beam, ConeKind kind, const ConeHit& h, const PathState& next, RenderScratch& s,
                   RenderCounters& counters) const;
  // The hits of a secondary cone's list shaded and weighted (their sum; `alpha` their
  // weights'), reached by a cone of `rate` from `apex`.
  Vec3 shade_list(const HitList& hits, const Vec3& apex, double rate, const PathState& next, double* alpha,
                  RenderScratch& s, RenderCounters& counters) const;
  // Hybrid mode: what shading the hit at its representative point may get wrong for its
  // footprint (kUnsureTexture, kUnsureTerminator, kUnsureHighlight).
  uint32_t unsure_of_shading(const ConeHit& h, const Material& m, const Vec3& view) const;
  // What the hit reflects of the ambient light (shading/ambient.h); `base` its albedo.
  Vec3 ambient(const ConeHit& h, const Material& m, const Vec3& base, const Vec3& view, RenderScratch& s,
               RenderCounters& counters) const;

  const Scene& scene_;
  const Accel& accel_;
  const Camera& camera_;
  const RenderOptions& o_;
  ConeTracer tracer_;
  ShadowConeSetup shadows_;
  AmbientConeSetup ambient_;
  bool ambient_enabled_;      // ambient_enabled()
  bool packets_;              // neighbouring cones culled as one packet
  bool depth_first_;          // culled cones stop their first pass where the neighbours settled
  double max_apex_;           // how far behind its surface a parallel reflected beam's apex may lie
  const Scene* see_through_;  // the scene when shadow rays must attenuate (ShadowRays)
  bool hybrid_;               // mark what each pixel is unsure of (PixelResult::unsure)
};

}  // namespace ct
