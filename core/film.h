// Film: the rendered image and its AOVs, interleaved float channels per pixel, in the
// order they are written to EXR. RGB is linear and includes the background; A is the
// geometry's coverage of the pixel's cone (1 - background fraction).
#pragma once

#include <string>
#include <vector>

namespace ct {

enum FilmChannel : int {
  kR,
  kG,
  kB,
  kA,
  kDepth,       // distance to the nearest hit's representative point (0: background)
  kCandidates,  // per-pixel counters (kConeWorkCounters, in its order), every cone
  kInoutTests,  // the pixel launched included
  kCoverageEvals,
  kHits,
  kBaseChannels
};

class Film {
 public:
  Film(int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return static_cast<int>(names_.size()); }
  const std::vector<std::string>& channel_names() const { return names_; }
  // Adds a named AOV channel (zero-initialised); returns its index.
  int add_channel(const std::string& name);

  float* pixel(int x, int y) { return data_.data() + (static_cast<size_t>(y) * width_ + x) * names_.size(); }
  const float* pixel(int x, int y) const {
    return data_.data() + (static_cast<size_t>(y) * width_ + x) * names_.size();
  }
  const std::vector<float>& data() const { return data_; }

 private:
  int width_, height_;
  std::vector<std::string> names_;
  std::vector<float> data_;
};

}  // namespace ct
