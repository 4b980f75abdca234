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
#include "tools/conetrace/stats_report.h"

namespace ct::cli {

namespace {

// An option naming one value of an enum (its table: core/enum_names.h). CLI11 checks the
// name against the table, and the help lists each value after `lead`.
template <class Enum>
CLI::Option* add_choice(CLI::App* command, const std::string& flag, Enum& value, const std::string& lead) {
  return command
      ->add_option_function<std::string>(
          flag, [&value](const std::string& name) { value = *value_named<Enum>(name); },
          lead + ": " + choices_text<Enum>())
      ->check(CLI::IsMember(names_of<Enum>()));
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string lower_extension(const std::string& path) {
  return lower(std::filesystem::path(path).extension().string());
}

// An output named NAME.deep.exr is a deep EXR.
constexpr std::string_view kDeepSuffix = ".deep.exr";
bool is_deep_path(const std::string& path) {
  return lower(std::filesystem::path(path).filename().string()).ends_with(kDeepSuffix);
}

void parse_resolution(const std::string& s, int* w, int* h) {
  const size_t x = s.find_first_of("xX");
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    size_t a = 0, b = 0;
    const long long ww = std::stoll(s.substr(0, x), &a);
    const long long hh = std::stoll(s.substr(x + 1), &b);
    if (a != x || b != s.size() - x - 1) throw std::invalid_argument("junk");
    if (ww < 1 || hh < 1 || ww > kMaxImageSide || hh > kMaxImageSide)
      throw UsageError("--res " + s + ": each dimension must be 1.." + std::to_string(kMaxImageSide));
    if (ww * hh > kMaxImagePixels)
      throw UsageError("--res " + s + ": at most " + std::to_string(kMaxImagePixels) + " pixels");
    *w = static_cast<int>(ww);
    *h = static_cast<int>(hh);
  } catch (const UsageError&) {
    throw;
  } catch (const std::exception&) {
    throw UsageError("--res " + s + ": expected WIDTHxHEIGHT, e.g. 1024x768");
  }
}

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

// What the render needs at its peak, estimated before the accelerator and the film are
// built: the scene (already loaded), the accelerator, the film with its AOVs (twice: the
// EXR writer's copy; one more channel set while Warnock adds its own), the PNG's display
// encoding, the deep samples at their most (`deep_samples` a pixel; twice: the deep
// writer's encoding), and what the libraries map at start-up.
void check_render_memory(const Scene& scene, AccelKind kind, const Camera& camera, bool film_needed, bool warnock,
                         bool png, int deep_samples, uint64_t limit) {
  constexpr uint64_t kLibraries = uint64_t{160} << 20;
  const uint64_t pixels = film_needed ? static_cast<uint64_t>(camera.width()) * static_cast<uint64_t>(camera.height())
                                      : 0;
  const uint64_t channels = 9 + (warnock ? 10 : 0);
  const uint64_t film = pixels * (2 * channels * sizeof(float) + (png ? 3 * sizeof(float) + 3 : 0)) +
                        (deep_samples > 0 ? 2 * deep_image_bytes_bound(pixels, deep_samples) : 0);
  const uint64_t accel = accel_memory_estimate(kind, scene);
  const uint64_t scene_bytes = scene.memory_bytes();
  const uint64_t needed = kLibraries + scene_bytes + accel + film;
  if (needed <= limit) return;
  std::string what = "the scene (" + format_bytes(scene_bytes) + "), the " + name_of(kind) + " accelerator (" +
                     format_bytes(accel) + "), the " + std::to_string(camera.width()) + "x" +
                     std::to_string(camera.height()) + " film (" + format_bytes(film) + ") and the libraries (" +
                     format_bytes(kLibraries) + ")";
  std::string hint;
  if (kind == AccelKind::embree_fatray) hint = "; --accel embree-box needs less";
  throw UsageError("the render " + over_memory_limit(needed, what, limit) + hint);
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

// --help shows the options in four groups, each added by one function below.
void add_scene_and_output_options(CLI::App* r, RenderArgs& a) {
  r->option_defaults()->group("Scene and output");
  r->add_option("scene", a.scene, "Scene file")->required();
  r->add_option("-o,--output", a.outputs,
                "Output image(s): .exr (linear RGBA + AOVs) and/or .png (OCIO display transform); "
                "repeat for both. Default: SCENE_STEM.exr in the current directory. A name ending in .deep.exr "
                "is a deep EXR (--deep)");
  r->add_flag("--deep", a.deep,
              "Also write a deep EXR (OpenEXR deep scanline): NAME.deep.exr beside the first EXR output NAME.exr, "
              "else beside the first output (SCENE_STEM.deep.exr without -o); any -o ending in .deep.exr is one, "
              "without --deep. "
              "Cone mode only. Per pixel one sample per hit-list entry it sees, front to back: R G B premultiplied "
              "by A, A the fraction of what lies behind that the sample hides (so \"over\" gives the pixel's "
              "coverage), Z = ZBack the hit's depth (surfaces are point samples). Pixels with no hit have no "
              "samples: the background is not a sample but the header's conetrace:background (linear RGB); the "
              "flat image is the flattened samples plus background x (1 - A)");
  r->add_option("--stats", a.stats_path, "Write counters, timings and settings as JSON");
  r->add_option("--res", a.res, "Resolution WIDTHxHEIGHT (default: the scene's)");
  r->add_option("-D,--define", a.defines, "Override a scene parameter: -D name=value (JSON scenes)");
  r->add_flag("-q,--quiet", a.quiet, "No progress bar and no summary");
  r->add_flag("--no-partial", a.no_partial,
              "On SIGINT or SIGTERM, write nothing (default: the finished tiles go to NAME.partial.exr beside "
              "each EXR output, deep beside a deep one, or beside the first output)");
  add_max_memory_option(r, a.max_memory);
  r->add_option("--max-rays", a.max_rays,
                "Most rays a ray-mode render may trace (pixels x --spp x (1 + --shadow-rays per spherical light "
                "+ --ambient-rays with --ambient cones); "
                "default 2^" +
                    std::to_string(kDefaultMaxRaysLog2) + ", about ten minutes on two cores)")
      ->check(CLI::Range(1LL, kMaxMaxRays));
}

// What changes the image: each a trade of speed for accuracy, or the paper's choice.
void add_quality_options(CLI::App* r, RenderArgs& a) {
  r->option_defaults()->group("Quality trades");
  add_choice(r, "--mode", a.mode, "Render mode");
  a.spp_option = r->add_option("--spp", a.spp, "Rays per pixel in ray mode (1: the centre ray)")
                     ->check(CLI::Range(1, kMaxSpp));
  add_choice(r, "--coverage", a.coverage, "Coverage kernels");
  r->add_option("--hitlist", a.hitlist, "K closest hits kept per cone")->check(CLI::Range(1, kMaxHitList));
  r->add_option("--shadow-hitlist", a.shadow_hitlist,
                "K closest occluders kept per shadow or ambient cone (these shade no hit; occluders past K let "
                "light through)")
      ->check(CLI::Range(1, kMaxHitList))
      ->capture_default_str();
  add_choice(r, "--footprint", a.footprint, "Primary cone radius at the screen");
  add_choice(r, "--composite", a.composite, "Hit-list compositing");
  add_choice(r, "--ray-precision", a.ray_precision, "Embree rays");
  r->add_option("--cylinder-segments", a.cylinder_segments, "Facets around tessellated NFF cylinders and cones")
      ->check(CLI::Range(kMinCylinderSegments, kMaxCylinderSegments));
  r->add_flag("--no-surface-merge", a.no_surface_merge,
              "Treat each facet of a tessellated cylinder or cone as a polygon of its own (default: the facets "
              "of one cylinder that face the eye the same way are one hit, as the paper counts objects, shaded "
              "once at the largest piece's point, and back facets that only its own front could show are "
              "skipped)");
  r->add_flag("--no-shadows", a.no_shadows, "No shadows: every light reaches every point that faces it");
  a.shadow_option = add_choice(r, "--shadow", a.shadow, "Shadows in cone mode (ray mode traces rays)");
  r->add_option("--shadow-rays", a.shadow_rays,
                "Shadow rays per hit toward each spherical light, stratified over it (--mode ray, or "
                "--shadow ray); point and directional lights take one")
      ->check(CLI::Range(1, kMaxSpp));
  r->add_option("--bounces", a.bounces,
                "Secondary cones followed per path: mirror reflections (materials with reflect > 0; NFF: Ks) and "
                "refractions (transmittance > 0; NFF: T), each a cone whose spread follows the surface's curvature "
                "and the material's reflect_spread or transmit_spread (0: none)")
      ->check(CLI::Range(0, kMaxBounces))
      ->capture_default_str();
  r->add_option("--bounce-rays", a.bounce_rays,
                "Ray mode: rays per reflection or refraction, spread over the reflect_spread (transmit_spread) a "
                "dull reflection (translucency) adds (one where it adds none)")
      ->check(CLI::Range(1, kMaxSpp))
      ->capture_default_str();
  r->add_option("--min-contribution", a.min_contribution,
                "Reflections and refractions are not followed where the product of the weights along their path "
                "falls below this")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  add_choice(r, "--ambient", a.ambient,
             "Ambient light from the scene's \"ambient\" colour (a scene without one, or black, has none)");
  r->add_option("--ambient-cones", a.ambient_cones,
                "Ambient cones per hit (cone mode, --ambient cones): one around the normal and a ring, each 1/N "
                "of the cosine-weighted hemisphere")
      ->check(CLI::Range(kMinAmbientCones, kMaxAmbientCones));
  r->add_option("--ambient-rays", a.ambient_rays,
                "Ambient rays per hit (ray mode, --ambient cones), cosine-weighted over the hemisphere, stratified")
      ->check(CLI::Range(1, kMaxSpp));
  r->add_option("--ambient-distance", a.ambient_distance,
                "Occluders farther than this do not hide the ambient light (0: half the diagonal of the finite "
                "shapes' bounds)")
      ->check(CLI::Range(0.0, 1e30));
  r->add_flag("--no-phong-clamp", a.no_phong_clamp,
              "Keep Phong exponents as given (default: clamp by the normal spread in the footprint)");
}

// What changes the speed only (the same image).
void add_acceleration_options(CLI::App* r, RenderArgs& a) {
  r->option_defaults()->group("Acceleration");
  add_choice(r, "--accel", a.accel, "Culling");
  r->add_option("--threads", a.threads, "Worker threads (0: every core)")->check(CLI::Range(0, kMaxThreads));
  r->add_flag("--warnock", a.warnock,
              "Cone mode through Warnock screen subdivision: block cones prune candidate lists (exact)");
  r->add_option("--warnock-min-block", a.warnock_min_block, "Blocks this wide and high or smaller trace their pixels")
      ->check(CLI::Range(1, kMaxWarnockMinBlock));
  r->add_option("--warnock-stop-unchanged", a.warnock_stop_unchanged,
                "Stop subdividing after this many levels that removed no candidate (0: never)")
      ->check(CLI::Range(0, kMaxWarnockStopUnchanged));
  r->add_flag("--no-warnock-opaque", a.no_warnock_opaque,
              "Do not shrink a block's list to one opaque primitive covering it in front of the rest");
  r->add_flag("--no-occlusion-cull", a.no_occlusion_cull,
              "Test every candidate, also those hidden behind the hits found so far and those behind K "
              "nearer hits (same image, slower; with --no-surface-merge, counts every primitive each cone "
              "touches)");
  r->add_flag("--no-depth-first", a.no_depth_first,
              "Cull each primary cone over its whole depth at once (default: first up to the depth that "
              "settled the previous cone, again over the whole depth only if that does not settle it; same image)");
  r->add_flag("--no-packets", a.no_packets,
              "Cull each pixel's cone alone (default: with fat rays, the axis rays of 8 neighbouring pixels "
              "traverse Embree's BVH as one packet; same image)");
}

void add_diagnostic_options(CLI::App* r, RenderArgs& a) {
  r->option_defaults()->group("Diagnostics");
  r->add_option("--pixel", a.pixel, "Render only pixel X,Y and print how it was computed");
}

// The options the render runs with, from the command line's.
RenderOptions render_options(const RenderArgs& a) {
  RenderOptions o;
  o.mode = a.mode;
  o.coverage = a.coverage;
  o.composite = a.composite;
  o.footprint = a.footprint;
  o.hitlist = a.hitlist;
  o.shadow_hitlist = a.shadow_hitlist;
  o.spp = a.spp;
  o.threads = a.threads;
  o.shadows = !a.no_shadows;
  o.shadow_method = a.mode == RenderMode::ray ? ShadowMethod::ray : a.shadow;
  o.shadow_rays = a.shadow_rays;
  o.bounces = a.bounces;
  o.bounce_rays = a.bounce_rays;
  o.min_contribution = a.min_contribution;
  o.ambient = a.ambient;
  o.ambient_cones = a.ambient_cones;
  o.ambient_rays = a.ambient_rays;
  o.ambient_distance = a.ambient_distance;
  o.phong_clamp = !a.no_phong_clamp;
  o.occlusion_cull = !a.no_occlusion_cull;
  o.depth_first = !a.no_depth_first;
  o.surface_merge = !a.no_surface_merge;
  o.packets = !a.no_packets;
  o.warnock = a.warnock;
  o.warnock_options.min_block = a.warnock_min_block;
  o.warnock_options.stop_unchanged = a.warnock_stop_unchanged;
  o.warnock_options.opaque_cover = !a.no_warnock_opaque;
  o.deep = a.deep || std::any_of(a.outputs.begin(), a.outputs.end(), is_deep_path);
  return o;
}

// What the run writes: the images (-o, or SCENE_STEM.exr), the finished tiles on a signal,
// and every path it may write, --stats included.
struct OutputPlan {
  std::vector<std::string> images;
  std::vector<PartialOutput> partials;
  std::vector<NamedPath> paths;
};

// Output paths are checked before any work: a typo must not cost a long render.
OutputPlan plan_outputs(const RenderArgs& a) {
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
    plan.images.push_back(std::filesystem::path(a.scene).stem().string() + ".exr");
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
  check_no_aliases({{"the scene", a.scene}}, plan.paths);
  return plan;
}

SceneLoadOptions load_options(const RenderArgs& a, uint64_t max_memory) {
  SceneLoadOptions lo;
  lo.cylinder_segments = a.cylinder_segments;
  lo.max_memory = max_memory;
  for (const std::string& d : a.defines) {
    const size_t eq = d.find('=');
    if (eq == std::string::npos || eq == 0) throw UsageError("-D " + d + ": expected name=value");
    lo.defines[d.substr(0, eq)] = d.substr(eq + 1);
  }
  return lo;
}

// Loads the scene, checks the meshes it names against the outputs (known only now: still
// before the expensive part) and prints its warnings.
Scene load_checked_scene(const std::string& path, const SceneLoadOptions& lo, const OutputPlan& plan,
                         RunReport& report) {
  Stopwatch load_clock;
  Scene scene = load_scene(path, lo);
  report.load_s = load_clock.seconds();
  std::vector<NamedPath> inputs = {{"the scene", path}};
  for (const std::string& mesh : scene.mesh_files) inputs.push_back({"the scene's mesh", mesh});
  if (inputs.size() > 1) check_no_aliases(inputs, plan.paths);
  for (const std::string& w : scene.warnings) std::fprintf(stderr, "conetrace: warning: %s\n", w.c_str());
  return scene;
}

// The camera, refused when the scene's own resolution is too large (--res is checked when
// parsed).
Camera checked_camera(const Scene& scene, const RenderOptions& o) {
  Camera camera = make_camera(scene, o);
  if (static_cast<long long>(camera.width()) * camera.height() > kMaxImagePixels) {
    const std::string message = "the scene's resolution " + std::to_string(camera.width()) + "x" +
                                std::to_string(camera.height()) + " exceeds " + std::to_string(kMaxImagePixels) +
                                " pixels (" + std::to_string(kMaxSquareImageSide) + "x" +
                                std::to_string(kMaxSquareImageSide) + "); render it smaller with --res";
    if (scene.camera.resolution_loc.file) throw SceneError({{scene.camera.resolution_loc, message, {}}});
    throw UsageError(message);
  }
  return camera;
}

// Ray mode's rays: each primary ray's hit traces --shadow-rays rays toward each spherical
// light that casts shadows (one toward the others, not counted: they cannot multiply) and,
// with --ambient cones under a sky that is not black, --ambient-rays ambient rays; where
// a material reflects and --bounces allows, every hit may be a mirror's, each level of
// reflection tracing --bounce-rays rays (one where no material widens its reflection) that
// hit as primary rays do.
void check_ray_budget(const RenderOptions& o, const Scene& scene, const Camera& camera, long long max_rays) {
  if (o.mode != RenderMode::ray) return;
  int spheres = 0;
  for (const Light& l : scene.lights) spheres += l.type == LightType::sphere && l.casts_shadows && o.shadows;
  const bool sky = o.ambient == AmbientMethod::cones &&
                   (scene.ambient.x > 0 || scene.ambient.y > 0 || scene.ambient.z > 0);
  const double per_hit = static_cast<double>(spheres) * o.shadow_rays + (sky ? o.ambient_rays : 0);
  const double primary = static_cast<double>(camera.width()) * camera.height() * o.spp;
  bool reflects = false, transmits = false, widens = false;
  for (const Material& m : scene.materials) {
    reflects = reflects || m.reflect > 0 || m.transmittance > 0;
    transmits = transmits || m.transmittance > 0;
    widens = widens || (m.reflect > 0 && m.reflect_spread > 0) || (m.transmittance > 0 && m.transmit_spread > 0);
  }
  double paths = 1;  // rays along reflections and refractions per primary ray, at most (itself included)
  if (reflects) {
    const double branches = (transmits ? 2.0 : 1.0) * (widens ? o.bounce_rays : 1);
    double level = 1;
    for (int d = 0; d < o.bounces; ++d) paths += level *= branches;
  }
  const double rays = primary * paths * (1.0 + per_hit);
  if (rays > static_cast<double>(max_rays)) {
    std::string what = std::to_string(static_cast<long long>(primary)) + " primary rays";
    std::string each;
    if (spheres > 0)
      each = std::to_string(o.shadow_rays) + " shadow rays toward each of " + std::to_string(spheres) +
             " spherical lights";
    if (sky) each += (each.empty() ? "" : " and ") + std::to_string(o.ambient_rays) + " ambient rays";
    if (paths > 1)
      each += (each.empty() ? "" : " and ") + std::string("up to ") +
              std::to_string(static_cast<long long>(paths - 1)) + " reflected and refracted rays";
    if (!each.empty())
      what = std::to_string(static_cast<long long>(rays)) + " rays (" + what + ", each with " + each + ")";
    throw UsageError("--spp " + std::to_string(o.spp) + " at " + std::to_string(camera.width()) + "x" +
                     std::to_string(camera.height()) + " asks for " + what + ", over the limit of " +
                     std::to_string(max_rays) + " (--max-rays raises it)");
  }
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
  RenderResult result = setup.options.warnock ? render_warnock(setup, &progress) : render_pixels(setup, &progress);
  end_cancellable_render();
  progress.finish();
  return result;
}

void write_images(const std::vector<std::string>& images, const RenderResult& result, const DisplayEncoder* display,
                  RunReport& report) {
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

}  // namespace

void add_render_command(CLI::App& app, RenderArgs& a) {
  CLI::App* r = app.add_subcommand("render", "Render a scene (.json, .nff, .obj, .ply, .off)");
  add_scene_and_output_options(r, a);
  add_quality_options(r, a);
  add_acceleration_options(r, a);
  add_diagnostic_options(r, a);
}

int run_render(const RenderArgs& a, const char* argv0) {
  RenderOptions o = render_options(a);
  if (a.warnock && o.mode != RenderMode::cone) throw UsageError("--warnock applies to --mode cone only");
  if (!a.res.empty()) parse_resolution(a.res, &o.width, &o.height);
  const uint64_t max_memory = max_memory_bytes(a.max_memory);
  if (a.spp_option->count() > 0 && o.mode != RenderMode::ray) throw UsageError("--spp applies to --mode ray only");
  if (o.deep && o.mode != RenderMode::cone)
    throw UsageError(std::string(a.deep ? "--deep" : "a .deep.exr output") +
                     " needs --mode cone: a deep sample is a hit-list entry, and ray mode keeps no hit list");
  if (a.shadow_option->count() > 0 && o.mode == RenderMode::ray)
    throw UsageError("--shadow applies to --mode cone only (ray mode traces --shadow-rays rays)");
  const OutputPlan plan = plan_outputs(a);
  const SceneLoadOptions lo = load_options(a, max_memory);

  RunReport report;
  report.scene_path = a.scene;
  report.options = o;
  report.accel_requested = a.accel;
  report.ray_precision = a.ray_precision;
  const Scene scene = load_checked_scene(a.scene, lo, plan, report);
  const Camera camera = checked_camera(scene, o);
  check_ray_budget(o, scene, camera, a.max_rays);
  CullingHints hints{camera.eye(), camera.tan_spread(), a.ray_precision == RayPrecision::float_triangles};
  const AccelKind kind = a.accel == AccelKind::automatic ? choose_accel(scene, hints).kind : a.accel;
  check_render_memory(scene, kind, camera, a.pixel.empty(), a.warnock, any_png(plan.images), o.deep ? o.hitlist : 0,
                      max_memory);

  Stopwatch build_clock;
  const std::unique_ptr<Accel> accel = make_accel(a.accel, scene, hints);
  report.build_s = build_clock.seconds();
  report.accel = accel.get();
  if (!a.pixel.empty()) return print_pixel_trace(a.pixel, RenderSetup(scene, *accel, camera, o));

  // A broken colour config must fail now, not after the render.
  std::unique_ptr<DisplayEncoder> display;
  if (any_png(plan.images)) display = std::make_unique<DisplayEncoder>(shipped_ocio_config(argv0));
  o.cancel = render_cancel_flag();
  const RenderResult result = render_cancellable(RenderSetup(scene, *accel, camera, o), !a.quiet);
  if (const int sig = interrupting_signal()) return finish_interrupted(sig, plan.partials, result);
  report.render_s = result.render_s;
  write_images(plan.images, result, display.get(), report);
  report.peak_rss_mib = peak_rss_mib();
  if (!a.stats_path.empty()) write_stats_json(a.stats_path, report, scene, result);
  if (!a.quiet) print_summary(std::cout, report, scene, result);
  return 0;
}

}  // namespace ct::cli
