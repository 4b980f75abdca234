#include "core/film.h"

namespace ct {

Film::Film(int width, int height)
    : width_(width), height_(height),
      names_{"R", "G", "B", "A", "Z", "count.candidates", "count.inout_tests",
             "count.coverage_evals", "count.hits"},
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
