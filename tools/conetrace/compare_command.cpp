// `conetrace compare A B`: per-channel error metrics between two images of equal size
// (RMSE, mean and max absolute difference over the pixels finite in both, and the NaN and
// inf counts of each image), as a table and optionally JSON. Exit 3 when a compared
// channel holds NaN or inf (kExitNonFinite), 2 for bad input.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "core/image_io/image_io.h"
#include "core/util/atomic_file.h"
#include "tools/conetrace/commands.h"
#include "tools/conetrace/image_metrics.h"
#include "tools/conetrace/output_paths.h"

namespace ct::cli {

void add_compare_command(CLI::App& app, CompareArgs& a) {
  CLI::App* c = app.add_subcommand("compare", "Error metrics between two images (EXR or PNG)");
  c->add_option("a", a.a, "First image")->required()->check(CLI::ExistingFile);
  c->add_option("b", a.b, "Second image")->required()->check(CLI::ExistingFile);
  a.channels_option = c->add_option(
      "--channels", a.channels,
      "Channels to compare: one letter each (RGBA, A) or a comma-separated list (Z,count.hits). "
      "Default: those of R, G, B, A that both images have");
  c->add_option("--json", a.json_path, "Also write the metrics as JSON");
  add_max_memory_option(c, a.max_memory);
}

int run_compare(const CompareArgs& a) {
  if (!a.json_path.empty()) {
    check_output_path({"--json", a.json_path});
    check_no_aliases({{"image A", a.a}, {"image B", a.b}}, {{"--json", a.json_path}});
  }
  const uint64_t max_memory = max_memory_bytes(a.max_memory);
  const ImageData ia = read_image(a.a, max_memory), ib = read_image(a.b, max_memory);
  if (ia.width != ib.width || ia.height != ib.height)
    throw UsageError("image sizes differ: " + std::to_string(ia.width) + "x" + std::to_string(ia.height) + " vs " +
                     std::to_string(ib.width) + "x" + std::to_string(ib.height));
  std::string note;
  const std::vector<std::string> channels = select_channels(a.channels, a.channels_option->count() > 0, ia, a.a, ib,
                                                            a.b, &note);
  if (!note.empty()) std::fprintf(stderr, "conetrace: note: %s\n", note.c_str());
  int width = 8;
  for (const std::string& name : channels) width = std::max(width, static_cast<int>(name.size()));
  nlohmann::json out = nlohmann::json::object();
  std::printf("%-*s %12s %12s %12s %10s %10s %10s %10s\n", width, "channel", "rmse", "mean_abs", "max_abs", "nan_a",
              "nan_b", "inf_a", "inf_b");
  std::string non_finite;
  for (const std::string& name : channels) {
    const ChannelMetrics m = measure_channel(ia, ib, name);
    std::printf("%-*s %12.6g %12.6g %12.6g %10llu %10llu %10llu %10llu\n", width, name.c_str(), m.rmse, m.mean_abs,
                m.max_abs, static_cast<unsigned long long>(m.nan_a), static_cast<unsigned long long>(m.nan_b),
                static_cast<unsigned long long>(m.inf_a), static_cast<unsigned long long>(m.inf_b));
    // NaN metrics (no pixel finite in both) become null.
    out[name] = {{"rmse", m.rmse},       {"mean_abs", m.mean_abs},
                 {"max_abs", m.max_abs}, {"nan_a", m.nan_a},
                 {"nan_b", m.nan_b},     {"inf_a", m.inf_a},
                 {"inf_b", m.inf_b},     {"pixels_compared", m.compared}};
    if (!m.all_finite()) non_finite += (non_finite.empty() ? "" : ", ") + name;
  }
  if (!a.json_path.empty()) {
    write_file_atomically(a.json_path, out.dump(2) + "\n");
  }
  if (!non_finite.empty()) {
    std::fprintf(stderr,
                 "conetrace: compare: NaN or inf in %s (counts above; the metrics are over the pixels "
                 "finite in both images): exit %d\n",
                 non_finite.c_str(), kExitNonFinite);
    return kExitNonFinite;
  }
  return 0;
}

}  // namespace ct::cli
