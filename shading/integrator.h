// Integrators: cone mode (one cone per pixel, the paper) and ray mode (N rays over the
// same footprint: the baseline and the reference). Tiles render in parallel with TBB;
// every pixel depends only on its own coordinates, so images are bit-identical for any
// thread count.
#pragma once

#include <atomic>
#include <cstdint>
#include <ostream>
#include <vector>

#include "accel/accel.h"
#include "accel/warnock.h"
#include "core/camera.h"
#include "core/coverage.h"
#include "core/film.h"
#include "core/progress.h"
#include "shading/composite.h"

namespace ct {

enum class RenderMode { cone, ray };

struct RenderOptions {
  RenderMode mode = RenderMode::cone;
  CoverageMethod coverage = CoverageMethod::exact;
  CompositeMethod composite = CompositeMethod::mask;
  Footprint footprint = Footprint::paper;
  int hitlist = 8;         // K closest hits kept per cone
  int spp = 1;             // rays per pixel in ray mode (1: the centre ray)
  int threads = 0;         // 0: every core
  int width = 0;           // 0: the scene's resolution
  int height = 0;
  bool phong_clamp = true; // clamp highlights by the normal spread inside the footprint
  bool occlusion_cull = true;  // skip candidates hidden behind the hits found so far (exact)
  bool depth_first = true;     // cull up to the previous cone's settled depth first (exact)
  bool packets = true;         // neighbouring pixels' fat rays as one packet (same image)
  bool shadows = true;
  // Tessellated cylinders as objects: the facets of one that face the apex the same way are
  // one hit, and back facets that only its own front could show are skipped.
  bool surface_merge = true;
  int tile_size = 16;
  bool warnock = false;    // cone mode through the Warnock driver
  WarnockOptions warnock_options;
  // Set (by the CLI's signal handler) to stop: tiles not yet started are skipped, so the
  // film holds the finished ones (RenderResult::pixels_done). Null: never stops.
  const std::atomic<bool>* cancel = nullptr;
};

struct RenderCounters {
  ConeCounters cones[static_cast<int>(ConeKind::count)];
  uint64_t primary_rays = 0, shadow_rays = 0, ray_tests = 0, ray_hits = 0;
  uint64_t hitlist_overflows = 0;  // cones with more hits than K, or candidates behind_list_end
  uint64_t behind_list_end = 0;    // candidates skipped behind K nearer standalone hits
  uint64_t merged_hits = 0;        // coplanar abutting hits merged into one
  uint64_t surface_merged_hits = 0;  // facets merged into another of their cylinder's hit
  uint64_t hidden_back_facets = 0;   // candidates skipped as back facets their own cylinder hides
  uint64_t depth_first_repeats = 0;  // cones whose depth-first culling had to run again
  RenderCounters& operator+=(const RenderCounters& o);
  ConeCounters total() const;
  ConeCounters& of(ConeKind k) { return cones[static_cast<int>(k)]; }
  const ConeCounters& of(ConeKind k) const { return cones[static_cast<int>(k)]; }
};

struct RenderResult {
  Film film;
  RenderCounters counters;
  WarnockCounters warnock;  // zero unless RenderOptions::warnock
  double render_s = 0;
  uint64_t pixels_done = 0;  // width * height unless RenderOptions::cancel stopped it
};

// What one pixel produced (and, for --pixel, how).
struct PixelResult {
  Vec3 rgb;
  double alpha = 0;
  double depth = 0;
  ConeCounters primary;  // this pixel's primary cone work, for the count AOVs
};

struct PixelTrace {
  Cone cone;
  std::vector<ConeHit> hits;     // the hit list, front to back
  std::vector<double> weights;   // visible weight of each
  std::vector<Vec3> colors;      // shaded colour of each
  uint64_t hits_total = 0;       // hits before truncation to K
};

class PixelRenderer {
 public:
  virtual ~PixelRenderer() = default;
  virtual PixelResult render_pixel(int x, int y, RenderCounters& counters, PixelTrace* trace) const = 0;
};

std::unique_ptr<PixelRenderer> make_cone_renderer(const Scene& scene, const Accel& accel,
                                                  const Camera& camera, const RenderOptions& o);
std::unique_ptr<PixelRenderer> make_ray_renderer(const Scene& scene, const Accel& accel,
                                                 const Camera& camera, const RenderOptions& o);

Camera make_camera(const Scene& scene, const RenderOptions& o);

inline bool cancelled(const RenderOptions& o) { return o.cancel && o.cancel->load(std::memory_order_relaxed); }

// Writes one pixel's result (colour, alpha, depth, count AOVs) into the film.
void store_pixel(Film& film, int x, int y, const PixelResult& px);

// Cone mode through the Warnock driver (render() calls it when o.warnock is set).
RenderResult render_warnock(const Scene& scene, const Accel& accel, const RenderOptions& o, Progress* progress);

// Renders the whole image. `progress` may be null.
RenderResult render(const Scene& scene, const Accel& accel, const RenderOptions& o, Progress* progress);

// Renders one pixel and describes how (the CLI's --pixel x,y).
void trace_pixel(const Scene& scene, const Accel& accel, const RenderOptions& o, int x, int y,
                 std::ostream& out);

}  // namespace ct
