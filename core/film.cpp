#include "core/film.h"

#include "core/cone_counters.h"

namespace ct {

static_assert(kBaseChannels - kCandidates == kConeWorkCounters.size(), "one count AOV per cone work counter");

namespace {

std::vector<std::string> base_channel_names() {
  std::vector<std::string> names = {"R", "G", "B", "A", "Z"};
  for (const Counter<ConeCounters>& c : kConeWorkCounters) names.push_back(std::string("count.") + c.name);
  return names;
}

}  // namespace

Film::Film(int width, int height)
    : width_(width), height_(height), names_(base_channel_names()),
      data_(static_cast<size_t>(width) * height * names_.size(), 0.0f) {}

int Film::add_channel(const std::string& name) {
  const size_t old_n = names_.size();
  std::vector<float> grown(static_cast<size_t>(width_) * height_ * (old_n + 1), 0.0f);
  for (size_t p = 0; p < static_cast<size_t>(width_) * height_; ++p)
    for (size_t c = 0; c < old_n; ++c) grown[p * (old_n + 1) + c] = data_[p * old_n + c];
  data_.swap(grown);
  names_.push_back(name);
  return static_cast<int>(old_n);
}

}  // namespace ct
