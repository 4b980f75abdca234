// The stats of one run: the JSON written by --stats and the summary printed at the end.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "shading/integrator.h"

namespace ct::cli {

struct RunReport {
  std::string scene_path;
  RenderOptions options;
  AccelKind accel_requested = AccelKind::automatic;
  const Accel* accel = nullptr;
  std::vector<std::string> outputs;
  std::string ocio;
  RayPrecision ray_precision = RayPrecision::exact;
  double load_s = 0, build_s = 0, render_s = 0, write_s = 0;
  double peak_rss_mib = 0;
};

void write_stats_json(const std::string& path, const RunReport& r, const Scene& scene, const RenderResult& result);
void print_summary(std::ostream& out, const RunReport& r, const Scene& scene, const RenderResult& result);

}  // namespace ct::cli
