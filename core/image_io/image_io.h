// Image I/O. OIIO encodes into memory and core/atomic_file writes the bytes, so every
// write is atomic and checked (a plugin that ignores fwrite's result cannot hide a full disk).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/film.h"

namespace ct {

// Linear float EXR with every film channel (RGBA + AOVs), zip compressed; `int_attributes`
// go into its header as they are (e.g. "conetrace:partial").
void write_exr(const std::string& path, const Film& film, const std::map<std::string, int>& int_attributes = {});
// The threads OpenEXR compresses an EXR's blocks of lines with: its global pool, shared by
// every EXR write of the process (OIIO's `exr_threads` and Imf::setGlobalThreadCount, set
// together so that OIIO's plugin does not set its own back). 0 = none (the writing thread
// compresses alone); the default is one per core, set before the first write.
void set_exr_threads(int n);
int exr_threads();
// 8-bit RGB PNG of already display-encoded bytes (width * height * 3).
void write_png_rgb8(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb);

// Reads an image's channels as float (tests and `conetrace compare`).
struct ImageData {
  int width = 0, height = 0;
  std::vector<std::string> channel_names;
  std::vector<float> pixels;  // interleaved
};
// Bad input throws SceneError naming the file: not a regular file (checked before OIIO
// opens it: /dev/zero would never end), not an image OIIO reads, deep, truncated or corrupt, or
// more than `max_bytes` (the run's memory limit) as float pixels.
ImageData read_image(const std::string& path, uint64_t max_bytes);

}  // namespace ct
