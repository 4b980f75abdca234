// `conetrace compare A B`: per-channel error metrics between two images of equal size
// (RMSE, mean and max absolute difference), as a table or JSON.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "core/image_io.h"
#include "tools/conetrace/commands.h"

namespace ct::cli {

void add_compare_command(CLI::App& app, CompareArgs& a) {
  CLI::App* c = app.add_subcommand("compare", "Error metrics between two images (EXR or PNG)");
  c->add_option("a", a.a, "First image")->required()->check(CLI::ExistingFile);
  c->add_option("b", a.b, "Second image")->required()->check(CLI::ExistingFile);
  c->add_option("--channels", a.channels, "Channel names to compare, e.g. RGBA or A");
  c->add_option("--json", a.json_path, "Also write the metrics as JSON");
  add_max_memory_option(c, a.max_memory);
}

int run_compare(const CompareArgs& a) {
  const uint64_t max_memory = max_memory_bytes(a.max_memory);
  const ImageData ia = read_image(a.a, max_memory), ib = read_image(a.b, max_memory);
  if (ia.width != ib.width || ia.height != ib.height)
    throw UsageError("image sizes differ: " + std::to_string(ia.width) + "x" + std::to_string(ia.height) + " vs " +
                     std::to_string(ib.width) + "x" + std::to_string(ib.height));
  auto index_of = [](const ImageData& im, const std::string& name) {
    for (size_t i = 0; i < im.channel_names.size(); ++i)
      if (im.channel_names[i] == name) return static_cast<int>(i);
    return -1;
  };
  nlohmann::json out = nlohmann::json::object();
  std::printf("%-8s %12s %12s %12s\n", "channel", "rmse", "mean_abs", "max_abs");
  for (char ch : a.channels) {
    const std::string name(1, ch);
    const int ca = index_of(ia, name), cb = index_of(ib, name);
    if (ca < 0 || cb < 0) throw UsageError("channel " + name + " is missing from one of the images");
    const size_t na = ia.channel_names.size(), nb = ib.channel_names.size();
    const size_t n = static_cast<size_t>(ia.width) * ia.height;
    double se = 0, sa = 0, mx = 0;
    for (size_t i = 0; i < n; ++i) {
      const double d = std::fabs(static_cast<double>(ia.pixels[i * na + ca]) - ib.pixels[i * nb + cb]);
      se += d * d;
      sa += d;
      mx = std::fmax(mx, d);
    }
    const double rmse = std::sqrt(se / n), mae = sa / n;
    std::printf("%-8s %12.6g %12.6g %12.6g\n", name.c_str(), rmse, mae, mx);
    out[name] = {{"rmse", rmse}, {"mean_abs", mae}, {"max_abs", mx}};
  }
  if (!a.json_path.empty()) {
    std::ofstream f(a.json_path);
    f << out.dump(2) << "\n";
  }
  return 0;
}

}  // namespace ct::cli
