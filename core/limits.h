// The fixed limits of input and options, each with why. The CLI's ranges, the loaders'
// checks, the help texts and the messages read them from here; README.md ("Limits") and
// scenes/FORMAT.md ("Numeric ranges") quote them. The memory limit (--max-memory) and its
// estimates are in core/util/resource_limits.h: they depend on the machine and the scene.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

namespace ct {

// Pixels a side of an image (--res, an NFF or JSON resolution). A side beyond it is a
// typo rather than a render, and is refused before anything is allocated.
constexpr int kMaxImageSide = 16384;

// Pixels of an image (8192 x 8192, 2^26): the film with its AOVs and the EXR writer's copy
// take about 72 bytes a pixel (4.5 GiB at the cap), and the partial EXR's pixel counts are int.
constexpr int kMaxSquareImageSide = 8192;
constexpr long long kMaxImagePixels = 1LL * kMaxSquareImageSide * kMaxSquareImageSide;

// Vertices of one polygon or mesh face, in every format: far beyond any real face, it
// stops a corrupt count before the loader reads or reserves that many.
constexpr long long kMaxPolygonVertices = 1'000'000;

// Facets around a tessellated NFF cylinder or cone (--cylinder-segments): 3 is the fewest
// that enclose the axis; at 4096 each facet spans under 0.1 degree, finer than a pixel
// shows at any resolution here.
constexpr int kMinCylinderSegments = 3;
constexpr int kMaxCylinderSegments = 4096;

// Hits kept per cone (--hitlist K): the hit list and the list end hold fixed arrays of
// this size, so no cone allocates.
constexpr int kMaxHitList = 64;

// Ambient cones per hit (--ambient-cones): at least a cap and one cone of the ring; beyond
// 64 the cones are narrower than a shadow cone's typical spread and rays would do.
constexpr int kMinAmbientCones = 2;
constexpr int kMaxAmbientCones = 64;

// Rays per pixel in ray mode (--spp): the noise of a reference falls as 1/sqrt(spp), to
// 1/256 of a pixel's contrast here; --max-rays bounds the whole render.
constexpr int kMaxSpp = 1 << 16;

// Reflected cones followed per path (--bounces): past a few, what is left weighs
// reflect^depth; 16 reaches 1e-5 of the first at reflect 0.5.
constexpr int kMaxBounces = 16;

// Secondary cones (reflected and refracted) traced for one primary cone at most. Each hit
// of a secondary cone's list may branch again, twice on glass: --min-contribution bounds
// the paths where the weights along them stay below 1 (at most bounces / min_contribution),
// this bounds them where they do not (a reflect of 5, --min-contribution 0). Counted.
constexpr int kMaxSecondaryCones = 512;

// A material's reflect_spread (radians): a dull reflection's extra half angle. Reflected
// cones are held to 80 degrees (core/geometry/cone_optics.h) whatever it is; past 1.5
// (86 degrees) a value is more likely degrees typed as radians.
constexpr double kMaxReflectSpread = 1.5;
// The largest index of refraction a material may have (diamond's is 2.4; past 100 nothing
// is transmitted at all but a hair around the normal).
constexpr double kMaxIor = 100;

// Primary rays of a ray-mode render (pixels x --spp): the default of --max-rays (about ten
// minutes on two cores), and the most it may be raised to (a count that fits int64).
constexpr int kDefaultMaxRaysLog2 = 32;
constexpr long long kDefaultMaxRays = 1LL << kDefaultMaxRaysLog2;
constexpr long long kMaxMaxRays = 1LL << 62;

// Worker threads (--threads): more than any machine this runs on has cores; a typo such as
// 10000 would otherwise start that many.
constexpr int kMaxThreads = 1024;

// Warnock blocks this wide or smaller trace their pixels (--warnock-min-block): at 4096
// the root block of most images is already a leaf, so a wider value only hides a typo.
constexpr int kMaxWarnockMinBlock = 4096;

// Levels of subdivision that removed no candidate before Warnock stops
// (--warnock-stop-unchanged): an image of kMaxImageSide has about 15 levels; 64 never binds.
constexpr int kMaxWarnockStopUnchanged = 64;

// Nesting of a JSON scene's arrays and objects: the reader recurses, so a 100,000-deep
// document must fail at its line instead of overflowing the stack.
constexpr int kMaxJsonNesting = 200;

// Every coordinate (vertices, sphere centres, plane points, the camera, lights) and every
// size or distance (radii, hither) in magnitude. Embree builds and traces in float and
// rejects rays whose origin exceeds about 1.8e18 (its ray.valid()); 1e15 leaves a factor
// of 1000 for what the renderer derives (centre + radius, the eye's distance, hit points
// of shadow rays, fat rays' inflation) and keeps squares of distances within float.
// Measured with tools/bench/numeric_range.py (scenes/FORMAT.md, "Numeric ranges").
constexpr double kMaxCoordinate = 1e15;

// What the accelerators may hand Embree at most (the guard behind kMaxCoordinate).
constexpr double kEmbreeSafeMagnitude = 1e18;

// Every colour channel (background, materials, lights after their intensity) and kd, ks.
// A pixel sums, per light, colour * (kd * material colour + ks): at most 1e27 per light
// here, far inside float's 3.4e38, which the EXR stores.
constexpr double kMaxColorValue = 1e9;

// "1e15": a power of ten as the messages and the documents write it.
inline std::string power_of_ten_text(double x) {
  return "1e" + std::to_string(static_cast<int>(std::lround(std::log10(x))));
}

}  // namespace ct
