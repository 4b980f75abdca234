// Image output. Every write is atomic: a temporary file in the target's directory, then
// rename, so an interrupted or failed run never leaves a half-written image behind.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/film.h"

namespace ct {

// Linear float EXR with every film channel (RGBA + AOVs), zip compressed.
void write_exr(const std::string& path, const Film& film);
// 8-bit RGB PNG of already display-encoded bytes (width * height * 3).
void write_png_rgb8(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb);

// Reads an image's channels as float (tests and `conetrace compare`).
struct ImageData {
  int width = 0, height = 0;
  std::vector<std::string> channel_names;
  std::vector<float> pixels;  // interleaved
};
// Bad input throws SceneError naming the file: not a regular file (checked before OIIO
// opens it: /dev/zero would never end), not an image OIIO reads, truncated or corrupt, or
// more than `max_bytes` (the run's memory limit) as float pixels.
ImageData read_image(const std::string& path, uint64_t max_bytes);

// Runs `write(tmp_path)` and renames tmp_path to `path`; removes the temporary file on
// failure and rethrows.
template <class F>
void write_atomically(const std::string& path, F&& write);
std::string temporary_path_for(const std::string& path);
void commit_temporary(const std::string& tmp, const std::string& path);
void discard_temporary(const std::string& tmp);

template <class F>
void write_atomically(const std::string& path, F&& write) {
  const std::string tmp = temporary_path_for(path);
  try {
    write(tmp);
    commit_temporary(tmp, path);
  } catch (...) {
    discard_temporary(tmp);
    throw;
  }
}

}  // namespace ct
