// The numeric range a scene must lie in, checked once over every loaded scene (whatever
// its format) so that finite input can neither abort inside Embree nor come out as inf or
// NaN. The limits and why (measured with tools/bench/numeric_range.py): scenes/FORMAT.md.
#pragma once

#include <functional>
#include <string>

#include "core/limits.h"
#include "core/scene.h"
#include "core/source_loc.h"

namespace ct {

// The reasons the messages give (the ranges themselves and why: core/limits.h).
inline const std::string kCoordinateRangeReason =
    "Embree works in float, so every coordinate, size and distance must be at most " +
    power_of_ten_text(kMaxCoordinate) + " in magnitude (scenes/FORMAT.md, \"Numeric ranges\")";
inline const std::string kColorRangeReason =
    "the image is stored in float, so colours, light intensities, kd and ks must lie in [0, " +
    power_of_ten_text(kMaxColorValue) + "] (scenes/FORMAT.md, \"Numeric ranges\")";

bool within_coordinate_range(double x);
bool within_coordinate_range(const Vec3& p);

// The text of a line of the file a SourceLoc names, for the caret display ("" if unknown).
using LineText = std::function<SourceLine(const SourceLoc&)>;

// Reports every value outside those ranges at its entity's file:line:col (several at once,
// as the loaders do). Throws SceneError.
void check_scene_ranges(const Scene& scene, const LineText& line_text);

}  // namespace ct
