// The stats of one run: the JSON written by --stats (the Python package's stats dict) and
// the summary the CLI prints at the end.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "accel/accel.h"
#include "shading/integrator.h"

namespace ct::api {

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

// The stats JSON (--stats; the package's stats dict), indented, with a final newline.
std::string stats_json_text(const RunReport& r, const Scene& scene, const RenderResult& result);
// Writes stats_json_text() to `path` atomically.
void write_stats_json(const std::string& path, const RunReport& r, const Scene& scene, const RenderResult& result);
void print_summary(std::ostream& out, const RunReport& r, const Scene& scene, const RenderResult& result);

}  // namespace ct::api
