// The CLI's commands: option declarations (CLI11) and what each command runs.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/limits.h"
#include "shading/integrator.h"
#include "tools/render_api/render_job.h"
#include "tools/render_api/render_settings.h"

namespace ct::cli {

// Bad command-line input found after parsing (exit code 2).
using UsageError = api::UsageError;

// `conetrace render`'s: the scene and every option of the shared table
// (tools/render_api/render_settings.h).
struct RenderArgs {
  std::string scene;
  api::RenderSettings settings;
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

// --max-memory SIZE on `compare` (render's is in the shared table), and its value in bytes
// ("" = the default; UsageError for a malformed size: tools/render_api/render_job.h).
void add_max_memory_option(CLI::App* command, std::string& value);
using api::max_memory_bytes;

void add_render_command(CLI::App& app, RenderArgs& args);
void add_compare_command(CLI::App& app, CompareArgs& args);
int run_render(const RenderArgs& args, const char* argv0);
int run_compare(const CompareArgs& args);

}  // namespace ct::cli
