// `conetrace render`: load, build the accelerator, render, write EXR/PNG and stats.
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <string_view>

#include "core/enum_names.h"
#include "core/image_io/deep_exr.h"
#include "core/image_io/image_io.h"
#include "core/limits.h"
#include "core/scene.h"
#include "core/util/resource_limits.h"
#include "core/util/stats.h"
#include "shading/color.h"
#include "tools/conetrace/commands.h"
#include "tools/conetrace/interrupt.h"
#include "tools/conetrace/output_paths.h"
#include "tools/render_api/render_job.h"
#include "tools/render_api/stats_report.h"

namespace ct::cli {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string lower_extension(const std::string& path) {
  return lower(std::filesystem::path(path).extension().string());
}

// An output named NAME.deep.exr is a deep EXR.
constexpr std::string_view kDeepSuffix = ".deep.exr";
using api::is_deep_path;

void parse_pixel(const std::string& s, int* x, int* y) {
  const size_t c = s.find(',');
  try {
    if (c == std::string::npos) throw std::invalid_argument("no comma");
    size_t a = 0, b = 0;
    *x = std::stoi(s.substr(0, c), &a);
    *y = std::stoi(s.substr(c + 1), &b);
    if (a != c || b != s.size() - c - 1) throw std::invalid_argument("junk");
  } catch (const std::exception&) {
    throw UsageError("--pixel " + s + ": expected X,Y, e.g. 256,128");
  }
}

// Where the finished tiles go when a signal stops the render.
struct PartialOutput {
  std::string path;
  bool deep;  // a deep EXR, beside a deep output
};

// Beside each EXR output (NAME.partial.exr, NAME.deep.partial.exr deep), or beside the
// first output when there is none.
std::vector<PartialOutput> partial_paths_for(const std::vector<std::string>& outputs) {
  std::vector<PartialOutput> partials;
  for (const std::string& out : outputs)
    if (lower_extension(out) == ".exr")
      partials.push_back({std::filesystem::path(out).replace_extension(".partial.exr").string(), is_deep_path(out)});
  if (partials.empty() && !outputs.empty())
    partials.push_back({std::filesystem::path(outputs.front()).replace_extension(".partial.exr").string(), false});
  return partials;
}

int finish_interrupted(int sig, const std::vector<PartialOutput>& partials, const RenderResult& result) {
  const uint64_t total = static_cast<uint64_t>(result.film.width()) * result.film.height();
  std::fprintf(stderr, "conetrace: interrupted by %s after %llu of %llu pixels\n",
               sig == SIGINT ? "SIGINT" : "SIGTERM", static_cast<unsigned long long>(result.pixels_done),
               static_cast<unsigned long long>(total));
  // The pixel count fits an EXR int.
  static_assert(kMaxImagePixels <= std::numeric_limits<int>::max());
  const std::map<std::string, int> marks = {{"conetrace:partial", 1},
                                            {"conetrace:pixels_done", static_cast<int>(result.pixels_done)},
                                            {"conetrace:pixels_total", static_cast<int>(total)}};
  for (const PartialOutput& p : partials) {
    if (p.deep) {
      write_deep_exr(p.path, result.deep, marks);
    } else {
      write_exr(p.path, result.film, marks);
    }
    std::fprintf(stderr, "conetrace: wrote the finished tiles to %s\n", p.path.c_str());
  }
  return 128 + sig;
}

// What the run writes: the images (-o, or SCENE_STEM.exr), the finished tiles on a signal,
// and every path it may write, --stats included.
struct OutputPlan {
  std::vector<std::string> images;
  std::vector<PartialOutput> partials;
  std::vector<NamedPath> paths;
};

// Output paths are checked before any work: a typo must not cost a long render.
OutputPlan plan_outputs(const std::string& scene, const api::RenderSettings& a) {
  const bool pixel_mode = !a.pixel.empty();
  // --pixel prints a trace and renders no image: a silent exit 0 without the files asked
  // for would read as success.
  if (pixel_mode && (!a.outputs.empty() || !a.stats_path.empty() || a.deep)) {
    std::vector<std::string> given;
    if (!a.outputs.empty()) given.push_back("-o");
    if (a.deep) given.push_back("--deep");
    if (!a.stats_path.empty()) given.push_back("--stats");
    std::string drop = given[0];
    for (size_t i = 1; i < given.size(); ++i) drop += (i + 1 == given.size() ? " and " : ", ") + given[i];
    throw UsageError("--pixel prints how one pixel was computed and writes no file: drop " + drop +
                     ", or drop --pixel to render the image");
  }
  OutputPlan plan;
  plan.images = a.outputs;
  if (plan.images.empty() && !pixel_mode)
    plan.images.push_back(std::filesystem::path(scene).stem().string() + ".exr");
  if (a.deep && std::none_of(plan.images.begin(), plan.images.end(), is_deep_path)) {
    const auto flat_exr = std::find_if(plan.images.begin(), plan.images.end(),
                                       [](const std::string& p) { return lower_extension(p) == ".exr"; });
    const std::string& beside = flat_exr != plan.images.end() ? *flat_exr : plan.images.front();
    plan.images.push_back(std::filesystem::path(beside).replace_extension(kDeepSuffix).string());
  }
  for (const std::string& out : plan.images) {
    const std::string ext = lower_extension(out);
    if (ext != ".exr" && ext != ".png") throw UsageError("-o " + out + ": the output must end in .exr or .png");
    plan.paths.push_back({"-o", out});
  }
  if (!a.stats_path.empty()) plan.paths.push_back({"--stats", a.stats_path});
  if (!a.no_partial) plan.partials = partial_paths_for(plan.images);
  for (const PartialOutput& p : plan.partials) plan.paths.push_back({"the partial output", p.path});
  for (const NamedPath& out : plan.paths) check_output_path(out);
  check_no_aliases({{"the scene", scene}}, plan.paths);
  return plan;
}

// Loads the scene, checks the meshes it names against the outputs (known only now: still
// before the expensive part) and prints its warnings.
Scene load_checked_scene(const std::string& path, const SceneLoadOptions& lo, const OutputPlan& plan,
                         api::RunReport& report) {
  Stopwatch load_clock;
  Scene scene = load_scene(path, lo);
  report.load_s = load_clock.seconds();
  std::vector<NamedPath> inputs = {{"the scene", path}};
  for (const std::string& mesh : scene.mesh_files) inputs.push_back({"the scene's mesh", mesh});
  if (inputs.size() > 1) check_no_aliases(inputs, plan.paths);
  for (const std::string& w : scene.warnings) std::fprintf(stderr, "conetrace: warning: %s\n", w.c_str());
  return scene;
}

bool any_png(const std::vector<std::string>& images) {
  for (const std::string& out : images)
    if (lower_extension(out) == ".png") return true;
  return false;
}

// --pixel: how one pixel was computed, on stdout.
int print_pixel_trace(const std::string& pixel, const RenderSetup& setup) {
  int x, y;
  parse_pixel(pixel, &x, &y);
  if (x < 0 || y < 0 || x >= setup.camera.width() || y >= setup.camera.height())
    throw UsageError("--pixel " + pixel + " lies outside the " + std::to_string(setup.camera.width()) + "x" +
                     std::to_string(setup.camera.height()) + " image");
  trace_pixel(setup, x, y, std::cout);
  return 0;
}

// Renders with a progress bar (on a terminal, unless quiet); a signal stops the render.
RenderResult render_cancellable(const RenderSetup& setup, bool verbose) {
  Progress progress("render", static_cast<uint64_t>(setup.camera.width()) * setup.camera.height(),
                    verbose && Progress::stderr_is_terminal());
  begin_cancellable_render();
  RenderResult result = render(setup, &progress);
  end_cancellable_render();
  progress.finish();
  return result;
}

void write_images(const std::vector<std::string>& images, const RenderResult& result, const DisplayEncoder* display,
                  api::RunReport& report) {
  Stopwatch write_clock;
  const Film& film = result.film;
  for (const std::string& out : images) {
    if (is_deep_path(out)) {
      write_deep_exr(out, result.deep);
    } else if (lower_extension(out) == ".exr") {
      write_exr(out, film);
    } else {
      write_png_rgb8(out, film.width(), film.height(), display->encode(film));
      report.ocio = display->description();
    }
    report.outputs.push_back(out);
  }
  report.write_s = write_clock.seconds();
}

// One option of the shared table as a CLI11 option: CLI11 converts and checks the value
// (range, choices) as the table says, then the table's setter stores it.
void add_table_option(CLI::App* r, const api::OptionSpec& spec, api::RenderSettings& s) {
  const auto store = [&spec, &s](api::OptionValue v) {
    spec.set(s, v);
    s.given.insert(spec.name);
  };
  CLI::Option* o = nullptr;
  switch (spec.type) {
    case api::OptionType::flag:
      o = r->add_flag_function(
          spec.flags, [store](std::int64_t n) { store(n > 0); }, spec.help);
      break;
    case api::OptionType::integer:
      o = r->add_option_function<long long>(
               spec.flags, [store](const long long& v) { store(v); }, spec.help)
              ->check(CLI::Range(static_cast<long long>(spec.min), static_cast<long long>(spec.max)));
      break;
    case api::OptionType::real:
      o = r->add_option_function<double>(
               spec.flags, [store](const double& v) { store(v); }, spec.help)
              ->check(CLI::Range(spec.min, spec.max));
      break;
    case api::OptionType::choice:
      o = r->add_option_function<std::string>(
               spec.flags, [store](const std::string& v) { store(v); }, spec.help)
              ->check(CLI::IsMember(spec.choices));
      break;
    case api::OptionType::text:
      o = r->add_option_function<std::string>(
          spec.flags, [store](const std::string& v) { store(v); }, spec.help);
      break;
    case api::OptionType::text_list:
      o = r->add_option_function<std::vector<std::string>>(
          spec.flags, [store](const std::vector<std::string>& v) { store(v); }, spec.help);
      break;
  }
  o->group(spec.group);
  if (spec.show_default) o->default_str(spec.value_text(spec.default_value()));
}

}  // namespace

// The scene, then every option of the table in its order (--help shows them in its groups).
void add_render_command(CLI::App& app, RenderArgs& a) {
  CLI::App* r = app.add_subcommand("render", "Render a scene (.json, .nff, .obj, .ply, .off)");
  r->option_defaults()->group(api::render_option_table().front().group);
  r->add_option("scene", a.scene, "Scene file")->required();
  for (const api::OptionSpec& spec : api::render_option_table()) add_table_option(r, spec, a.settings);
}

int run_render(const RenderArgs& args, const char* argv0) {
  api::RenderSettings a = args.settings;
  api::resolve(a);
  RenderOptions& o = a.options;
  if (!a.res.empty()) api::parse_resolution(a.res, &o.width, &o.height);
  const uint64_t max_memory = max_memory_bytes(a.max_memory);
  api::check_mode_options(a);
  const OutputPlan plan = plan_outputs(args.scene, a);
  const SceneLoadOptions lo = api::load_options(a, max_memory);

  api::RunReport report;
  report.scene_path = args.scene;
  report.options = o;
  report.accel_requested = a.accel;
  report.ray_precision = a.ray_precision;
  const Scene scene = load_checked_scene(args.scene, lo, plan, report);
  // The scene's own defaults ("render" in its JSON) under the flags given.
  if (!scene.render_defaults.empty()) {
    api::apply_scene_defaults(scene, a);
    api::resolve(a);
    api::check_mode_options(a);
    report.options = o;
  }
  const api::PreparedRender prepared = api::prepare_render(scene, a, max_memory, a.pixel.empty(),
                                                           any_png(plan.images));
  report.build_s = prepared.build_s;
  report.accel = prepared.accel.get();
  if (!a.pixel.empty()) return print_pixel_trace(a.pixel, RenderSetup(scene, *prepared.accel, prepared.camera, o));

  // A broken colour config must fail now, not after the render.
  std::unique_ptr<DisplayEncoder> display;
  if (any_png(plan.images)) display = std::make_unique<DisplayEncoder>(shipped_ocio_config(argv0));
  o.cancel = render_cancel_flag();
  const RenderResult result = render_cancellable(RenderSetup(scene, *prepared.accel, prepared.camera, o), !a.quiet);
  if (const int sig = interrupting_signal()) return finish_interrupted(sig, plan.partials, result);
  report.render_s = result.render_s;
  write_images(plan.images, result, display.get(), report);
  report.peak_rss_mib = peak_rss_mib();
  if (!a.stats_path.empty()) write_stats_json(a.stats_path, report, scene, result);
  if (!a.quiet) print_summary(std::cout, report, scene, result);
  return 0;
}

}  // namespace ct::cli
