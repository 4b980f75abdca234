// What `conetrace compare` measures: see image_metrics.h.
#include "tools/conetrace/image_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tools/conetrace/commands.h"

namespace ct::cli {

namespace {

int channel_index(const ImageData& im, const std::string& name) {
  const auto it = std::find(im.channel_names.begin(), im.channel_names.end(), name);
  return it == im.channel_names.end() ? -1 : static_cast<int>(it - im.channel_names.begin());
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::vector<std::string> split_request(const std::string& requested, const ImageData& a, const ImageData& b) {
  std::vector<std::string> names;
  if (requested.find(',') != std::string::npos) {
    size_t start = 0;
    for (;;) {
      const size_t comma = requested.find(',', start);
      names.push_back(requested.substr(start, comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    for (const std::string& n : names)
      if (n.empty()) throw UsageError("--channels " + requested + ": an empty name in the list");
    return names;
  }
  // One name both images have ("count.hits", "Z"), else one letter per channel ("RGBA").
  if (channel_index(a, requested) >= 0 && channel_index(b, requested) >= 0) return {requested};
  for (char c : requested) names.emplace_back(1, c);
  return names;
}

}  // namespace

std::vector<std::string> select_channels(const std::string& requested, bool given, const ImageData& a,
                                         const std::string& a_path, const ImageData& b, const std::string& b_path,
                                         std::string* note) {
  std::vector<std::string> names;
  if (!given) {
    std::vector<std::string> missing;
    for (const char* n : {"R", "G", "B", "A"}) {
      const bool in_a = channel_index(a, n) >= 0, in_b = channel_index(b, n) >= 0;
      if (in_a && in_b) names.push_back(n);
      else
        missing.push_back(std::string(n) + (in_a || in_b ? " (not in " + (in_a ? b_path : a_path) + ")"
                                                         : std::string(" (in neither)")));
    }
    if (names.empty())
      throw UsageError("the images share none of R, G, B, A (" + a_path + " has " + joined(a.channel_names) + "; " +
                       b_path + " has " + joined(b.channel_names) + "): name the channels with --channels");
    if (!missing.empty()) *note = "comparing " + joined(names) + ": left out " + joined(missing);
    return names;
  }
  if (requested.empty())
    throw UsageError("--channels is empty: name at least one channel, e.g. RGBA or Z,count.hits");
  names = split_request(requested, a, b);
  for (size_t i = 0; i < names.size(); ++i) {
    if (std::find(names.begin(), names.begin() + static_cast<long>(i), names[i]) !=
        names.begin() + static_cast<long>(i))
      throw UsageError("--channels " + requested + ": channel " + names[i] + " is named more than once");
    for (const auto& [im, path] : {std::pair{&a, &a_path}, std::pair{&b, &b_path}})
      if (channel_index(*im, names[i]) < 0)
        throw UsageError("channel " + names[i] + " is missing from " + *path + ", which has " +
                         joined(im->channel_names));
  }
  return names;
}

ChannelMetrics measure_channel(const ImageData& a, const ImageData& b, const std::string& name) {
  const size_t ca = static_cast<size_t>(channel_index(a, name)), cb = static_cast<size_t>(channel_index(b, name));
  const size_t na = a.channel_names.size(), nb = b.channel_names.size();
  const size_t pixels = static_cast<size_t>(a.width) * static_cast<size_t>(a.height);
  ChannelMetrics m;
  m.name = name;
  double se = 0, sa = 0, mx = 0;
  for (size_t i = 0; i < pixels; ++i) {
    const float va = a.pixels[i * na + ca], vb = b.pixels[i * nb + cb];
    m.nan_a += std::isnan(va), m.nan_b += std::isnan(vb);
    m.inf_a += std::isinf(va), m.inf_b += std::isinf(vb);
    if (!std::isfinite(va) || !std::isfinite(vb)) continue;
    const double d = std::fabs(static_cast<double>(va) - static_cast<double>(vb));
    se += d * d;
    sa += d;
    mx = std::max(mx, d);
    ++m.compared;
  }
  if (m.compared == 0) {
    m.rmse = m.mean_abs = m.max_abs = std::numeric_limits<double>::quiet_NaN();
  } else {
    const double n = static_cast<double>(m.compared);
    m.rmse = std::sqrt(se / n);
    m.mean_abs = sa / n;
    m.max_abs = mx;
  }
  return m;
}

}  // namespace ct::cli
