// The CLI's commands: option declarations (CLI11) and what each command runs.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/limits.h"
#include "shading/integrator.h"

namespace ct::cli {

// Bad command-line input found after parsing (exit code 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RenderArgs {
  std::string scene;
  std::vector<std::string> outputs;
  std::string stats_path;
  std::string res;
  AccelKind accel = AccelKind::automatic;
  RenderMode mode = RenderMode::cone;
  CoverageMethod coverage = CoverageMethod::exact;
  CompositeMethod composite = CompositeMethod::mask;
  Footprint footprint = Footprint::paper;
  std::string pixel;
  std::vector<std::string> defines;
  int threads = 0;
  int hitlist = 8;
  int shadow_hitlist = RenderOptions{}.shadow_hitlist;
  int spp = 1;
  int cylinder_segments = 16;
  bool no_shadows = false;
  ShadowMethod shadow = ShadowMethod::cone;
  int shadow_rays = 1;
  int bounces = RenderOptions{}.bounces;
  int bounce_rays = RenderOptions{}.bounce_rays;
  double min_contribution = RenderOptions{}.min_contribution;
  AmbientMethod ambient = AmbientMethod::off;
  int ambient_cones = 6;
  int ambient_rays = 16;
  double ambient_distance = 0;
  bool no_phong_clamp = false;
  RayPrecision ray_precision = RayPrecision::exact;
  bool warnock = false;
  int warnock_min_block = 4;
  int warnock_stop_unchanged = 0;
  bool no_warnock_opaque = false;
  bool no_occlusion_cull = false;
  bool no_depth_first = false;
  bool no_surface_merge = false;
  bool no_packets = false;
  bool quiet = false;
  bool no_partial = false;
  bool deep = false;
  std::string max_memory;  // "" = default_memory_limit()
  long long max_rays = kDefaultMaxRays;
  CLI::Option* spp_option = nullptr;
  CLI::Option* shadow_option = nullptr;
};

// `conetrace compare` exits 3 when a compared channel holds NaN or inf.
constexpr int kExitNonFinite = 3;

struct CompareArgs {
  std::string a, b;
  std::string channels;
  CLI::Option* channels_option = nullptr;
  std::string json_path;
  std::string max_memory;
};

// --max-memory SIZE on a command, and its value in bytes ("" = the default). Throws
// UsageError for a malformed size.
void add_max_memory_option(CLI::App* command, std::string& value);
uint64_t max_memory_bytes(const std::string& value);

void add_render_command(CLI::App& app, RenderArgs& args);
void add_compare_command(CLI::App& app, CompareArgs& args);
int run_render(const RenderArgs& args, const char* argv0);
int run_compare(const CompareArgs& args);

}  // namespace ct::cli
