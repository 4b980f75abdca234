// What `conetrace compare` measures: which channels of two images it compares, and per
// channel the error over the pixels finite in both, with the NaN and inf counts of each.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/image_io/image_io.h"

namespace ct::cli {

// The channels to compare. `requested` is --channels: a comma-separated list of names
// ("R,G,B", "Z,count.hits"), one name both images have ("count.hits"), or a run of
// one-letter names ("RGBA"). Without --channels (`given` false): those of R, G, B, A that
// both images have; `note` then says which were left out and why. Throws UsageError for
// an empty list, a name given twice or a channel an image lacks.
std::vector<std::string> select_channels(const std::string& requested, bool given, const ImageData& a,
                                         const std::string& a_path, const ImageData& b, const std::string& b_path,
                                         std::string* note);

struct ChannelMetrics {
  std::string name;
  uint64_t compared = 0;                       // pixels where both values are finite
  double rmse = 0, mean_abs = 0, max_abs = 0;  // over those pixels (NaN if there are none)
  uint64_t nan_a = 0, nan_b = 0, inf_a = 0, inf_b = 0;
  bool all_finite() const { return nan_a + nan_b + inf_a + inf_b == 0; }
};

// Requires equal sizes and the channel in both images.
ChannelMetrics measure_channel(const ImageData& a, const ImageData& b, const std::string& name);

}  // namespace ct::cli
