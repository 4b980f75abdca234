// Deep EXR (OpenEXR's deep scanline files): the samples of a DeepImage, channels R, G, B,
// A, Z, ZBack as float, one line per scanline block, zip compressed. The background is
// not a sample: it goes into the header as `conetrace:background` (v3f, linear RGB).
#pragma once

#include <map>
#include <string>

#include "core/deep_image.h"

namespace ct {

// Encoded in memory and written through core/atomic_file (atomic, every write checked);
// `int_attributes` go into the header as they are (e.g. "conetrace:partial").
void write_deep_exr(const std::string& path, const DeepImage& image,
                    const std::map<std::string, int>& int_attributes = {});

// Reads a deep scanline EXR's R, G, B, A, Z and ZBack (a channel the file lacks reads 0)
// and `conetrace:background` when present. Throws std::runtime_error naming the file.
DeepImage read_deep_exr(const std::string& path);

}  // namespace ct
