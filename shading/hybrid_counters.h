// What hybrid mode marks and refines (shading/hybrid.h): the indicators a cone pixel sets
// and what the refinement did with them.
#pragma once

#include <cstdint>
#include <iterator>

namespace ct {

// What a cone pixel was unsure of (PixelResult::unsure), one bit each.
enum UnsureBit : uint32_t {
  kUnsureOverflow = 1u << 0,    // its hit list dropped hits past K
  kUnsureEdge = 1u << 1,        // more than one surface, or the background, shares the footprint
  kUnsurePenumbra = 1u << 2,    // a shadow cone saw part of its light
  kUnsureTexture = 1u << 3,     // a checker edge crosses a hit's footprint (the checker is point-sampled)
  kUnsureSecondary = 1u << 4,   // a reflected or refracted cone was traced
  kUnsureTerminator = 1u << 5,  // a light grazes a sphere within its footprint's spread of normals
  kUnsureHighlight = 1u << 6,   // a Phong highlight narrower than that spread lies near the footprint
};
struct UnsureName {
  UnsureBit bit;
  const char* name;
  const char* help;
};
inline constexpr UnsureName kUnsureNames[] = {
    {kUnsureOverflow, "overflow", "the hit list dropped hits past K"},
    {kUnsureEdge, "edge", "more than one surface, or the background, shares the footprint"},
    {kUnsurePenumbra, "penumbra", "a shadow cone saw part of its light"},
    {kUnsureTexture, "texture", "a checker edge crosses a hit's footprint (point-sampled)"},
    {kUnsureSecondary, "secondary", "a reflected or refracted cone was traced"},
    {kUnsureTerminator, "terminator", "a light grazes a sphere within the footprint's spread of normals"},
    {kUnsureHighlight, "highlight", "a Phong highlight narrower than that spread lies near the footprint"}};
inline constexpr int kUnsureKinds = static_cast<int>(std::size(kUnsureNames));

// Rays of a marked pixel's first batch (doubled from there).
inline constexpr int kHybridFirstSpp = 16;

// What the refinement did (the stats JSON's "hybrid").
struct HybridCounters {
  uint64_t marked_by[kUnsureKinds] = {};  // pixels marked, by indicator (a pixel may count under several)
  uint64_t marked = 0;                    // pixels with any mark: each got a first batch of rays
  uint64_t cone_kept = 0;                 // of those, where the cone agreed with the rays
  uint64_t refined = 0;                   // where the rays replaced the cone
  uint64_t at_max_spp = 0;                // of those, stopped by --hybrid-max-spp before the target
  uint64_t rays = 0;                      // primary rays traced for the refinement, every batch
  double pixel_tolerance = 0;             // the even share of the error per marked pixel (shading/hybrid.h)
  double rays_per_sigma = 0;              // a refined pixel's rays per unit of its standard deviation
  double image_mean = 0;                  // the cone image's mean over R, G, B
  double refine_s = 0;                    // the refinement's time (in the render time too)
};

}  // namespace ct
