// The numeric range a scene must lie in, checked once over every loaded scene (whatever
// its format) so that finite input can neither abort inside Embree nor come out as inf or
// NaN. The limits and why (measured with tools/bench/numeric_range.py): scenes/FORMAT.md.
#pragma once

#include <functional>
#include <string>

#include "core/scene.h"
#include "core/source_loc.h"

namespace ct {

// Every coordinate (vertices, sphere centres, plane points, the camera, lights) and every
// size or distance (radii, hither) in magnitude. Embree builds and traces in float and
// rejects rays whose origin exceeds about 1.8e18 (its ray.valid()); 1e15 leaves a factor
// of 1000 for what the renderer derives (centre + radius, the eye's distance, hit points
// of shadow rays, fat rays' inflation) and keeps squares of distances within float.
constexpr double kMaxCoordinate = 1e15;

// What the accelerators may hand Embree at most (the guard behind kMaxCoordinate).
constexpr double kEmbreeSafeMagnitude = 1e18;

// Every colour channel (background, materials, lights after their intensity) and kd, ks.
// A pixel sums, per light, colour * (kd * material colour + ks): at most 1e27 per light
// here, far inside float's 3.4e38, which the EXR stores.
constexpr double kMaxColorValue = 1e9;

// The reasons the messages give.
inline constexpr const char* kCoordinateRangeReason =
    "Embree works in float, so every coordinate, size and distance must be at most 1e15 in "
    "magnitude (scenes/FORMAT.md, \"Numeric ranges\")";
inline constexpr const char* kColorRangeReason =
    "the image is stored in float, so colours, light intensities, kd and ks must lie in "
    "[0, 1e9] (scenes/FORMAT.md, \"Numeric ranges\")";

bool within_coordinate_range(double x);
bool within_coordinate_range(const Vec3& p);

// The text of a line of the file a SourceLoc names, for the caret display ("" if unknown).
using LineText = std::function<SourceLine(const SourceLoc&)>;

// Reports every value outside those ranges at its entity's file:line:col (several at once,
// as the loaders do). Throws SceneError.
void check_scene_ranges(const Scene& scene, const LineText& line_text);

}  // namespace ct
