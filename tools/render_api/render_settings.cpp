#include "tools/render_api/render_settings.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/scene.h"
#include "core/scene_io/scene_io_text.h"
#include "core/util/resource_limits.h"

namespace ct::api {

namespace {

// Each maker below takes the field an option sets as a function from the settings to a
// reference, so that get and set (and the default, get of RenderSettings{}) come from one place.
template <class T>
using Field = T& (*)(RenderSettings&);

template <class T>
const T& read(Field<T> field, const RenderSettings& s) {
  return field(const_cast<RenderSettings&>(s));
}

OptionSpec base(const char* flags, const char* group, OptionScope scope, OptionType type, std::string help) {
  OptionSpec o;
  o.flags = flags;
  std::string name = flags;
  name = name.substr(name.rfind("--") + 2);
  std::replace(name.begin(), name.end(), '-', '_');
  o.name = name;
  o.group = group;
  o.scope = scope;
  o.type = type;
  o.help = std::move(help);
  return o;
}

// A flag; `negated`: the field is its opposite (--no-shadows sets shadows = false).
OptionSpec flag(const char* flags, const char* group, OptionScope scope, Field<bool> field, bool negated,
                std::string help) {
  OptionSpec o = base(flags, group, scope, OptionType::flag, std::move(help));
  o.set = [field, negated](RenderSettings& s, const OptionValue& v) { field(s) = std::get<bool>(v) != negated; };
  o.get = [field, negated](const RenderSettings& s) -> OptionValue { return read(field, s) != negated; };
  return o;
}

template <class Int>
OptionSpec integer(const char* flags, const char* group, OptionScope scope, Field<Int> field, long long min,
                   long long max, std::string help, bool show_default = false) {
  OptionSpec o = base(flags, group, scope, OptionType::integer, std::move(help));
  o.min = static_cast<double>(min);
  o.max = static_cast<double>(max);
  o.show_default = show_default;
  o.set = [field](RenderSettings& s, const OptionValue& v) { field(s) = static_cast<Int>(std::get<long long>(v)); };
  o.get = [field](const RenderSettings& s) -> OptionValue { return static_cast<long long>(read(field, s)); };
  return o;
}

OptionSpec real(const char* flags, const char* group, OptionScope scope, Field<double> field, double min, double max,
                std::string help, bool show_default = false) {
  OptionSpec o = base(flags, group, scope, OptionType::real, std::move(help));
  o.min = min;
  o.max = max;
  o.show_default = show_default;
  o.set = [field](RenderSettings& s, const OptionValue& v) { field(s) = std::get<double>(v); };
  o.get = [field](const RenderSettings& s) -> OptionValue { return read(field, s); };
  return o;
}

// One value of an enum, by the names of its table (core/enum_names.h); the help lists them.
template <class Enum>
OptionSpec choice(const char* flags, const char* group, Field<Enum> field, const std::string& lead) {
  OptionSpec o = base(flags, group, OptionScope::render, OptionType::choice, lead + ": " + choices_text<Enum>());
  o.choices = names_of<Enum>();
  o.set = [field](RenderSettings& s, const OptionValue& v) {
    field(s) = *value_named<Enum>(std::get<std::string>(v));
  };
  o.get = [field](const RenderSettings& s) -> OptionValue { return std::string(name_of(read(field, s))); };
  return o;
}

template <class T>
OptionSpec text(const char* flags, const char* group, OptionScope scope, Field<T> field, std::string help) {
  OptionSpec o = base(flags, group, scope, std::is_same_v<T, std::string> ? OptionType::text : OptionType::text_list,
                      std::move(help));
  o.set = [field](RenderSettings& s, const OptionValue& v) { field(s) = std::get<T>(v); };
  o.get = [field](const RenderSettings& s) -> OptionValue { return read(field, s); };
  return o;
}

// The fields, one accessor each (a captureless lambda converts to Field<T>).
#define CT_FIELD(type, expr) static_cast<Field<type>>([](RenderSettings& s) -> type& { return s.expr; })

constexpr const char* kOutput = "Scene and output";
constexpr const char* kQuality = "Quality trades";
constexpr const char* kAcceleration = "Acceleration";
constexpr const char* kDiagnostics = "Diagnostics";
constexpr OptionScope kRender = OptionScope::render;
constexpr OptionScope kLoad = OptionScope::load;
constexpr OptionScope kCli = OptionScope::cli;

std::vector<OptionSpec> make_table() {
  std::vector<OptionSpec> t;
  // Scene and output.
  t.push_back(text("-o,--output", kOutput, kCli, CT_FIELD(std::vector<std::string>, outputs),
                   "Output image(s): .exr (linear RGBA + AOVs) and/or .png (OCIO display transform); "
                   "repeat for both. Default: SCENE_STEM.exr in the current directory. A name ending in .deep.exr "
                   "is a deep EXR (--deep)"));
  t.push_back(flag("--deep", kOutput, kCli, CT_FIELD(bool, deep), false,
                   "Also write a deep EXR (OpenEXR deep scanline): NAME.deep.exr beside the first EXR output "
                   "NAME.exr, else beside the first output (SCENE_STEM.deep.exr without -o); any -o ending in "
                   ".deep.exr is one, without --deep. "
                   "Cone mode only. Per pixel one sample per hit-list entry it sees, front to back: R G B "
                   "premultiplied by A, A the fraction of what lies behind that the sample hides (so \"over\" gives "
                   "the pixel's coverage), Z = ZBack the hit's depth (surfaces are point samples). Pixels with no "
                   "hit have no samples: the background is not a sample but the header's conetrace:background "
                   "(linear RGB); the flat image is the flattened samples plus background x (1 - A)"));
  t.push_back(text("--stats", kOutput, kCli, CT_FIELD(std::string, stats_path),
                   "Write counters, timings and settings as JSON"));
  t.push_back(
      text("--res", kOutput, kRender, CT_FIELD(std::string, res), "Resolution WIDTHxHEIGHT (default: the scene's)"));
  t.push_back(text("-D,--define", kOutput, kCli, CT_FIELD(std::vector<std::string>, defines),
                   "Override a scene parameter: -D name=value (JSON scenes)"));
  t.push_back(flag("-q,--quiet", kOutput, kCli, CT_FIELD(bool, quiet), false, "No progress bar and no summary"));
  t.push_back(flag("--no-partial", kOutput, kCli, CT_FIELD(bool, no_partial), false,
                   "On SIGINT or SIGTERM, write nothing (default: the finished tiles go to NAME.partial.exr beside "
                   "each EXR output, deep beside a deep one, or beside the first output)"));
  t.push_back(text("--max-memory", kOutput, kLoad, CT_FIELD(std::string, max_memory),
                   "Memory the run may use, e.g. 512M or 8G (default: half the physical memory, " +
                       format_bytes(default_memory_limit()) +
                       " here). Files read whole, the scene, the accelerator and the film are "
                       "estimated against it before they are built; a run that needs more exits 2"));
  t.push_back(integer("--max-rays", kOutput, kRender, CT_FIELD(long long, max_rays), 1, kMaxMaxRays,
                      "Most rays a ray-mode render may trace (pixels x --spp x (1 + --shadow-rays per spherical "
                      "light + --ambient-rays with --ambient cones); default 2^" +
                          std::to_string(kDefaultMaxRaysLog2) + ", about ten minutes on two cores)"));

  // What changes the image: each a trade of speed for accuracy, or the paper's choice.
  t.push_back(choice("--mode", kQuality, CT_FIELD(RenderMode, options.mode), "Render mode"));
  t.push_back(integer("--spp", kQuality, kRender, CT_FIELD(int, options.spp), 1, kMaxSpp,
                      "Rays per pixel in ray mode (1: the centre ray)"));
  t.push_back(real("--target-error", kQuality, kRender, CT_FIELD(double, options.target_error), 1e-6, 1.0,
                   "Hybrid mode: the relative RMSE (over the image's mean) the rays in the pixels the cones mark "
                   "as unsure aim at, each marked pixel allowed its share"));
  t.push_back(integer("--hybrid-max-spp", kQuality, kRender, CT_FIELD(int, options.hybrid_max_spp), 1, kMaxSpp,
                      "Hybrid mode: the most rays one marked pixel's last batch may take (its batches double from "
                      "16)"));
  t.push_back(choice("--coverage", kQuality, CT_FIELD(CoverageMethod, options.coverage), "Coverage kernels"));
  t.push_back(integer("--hitlist", kQuality, kRender, CT_FIELD(int, options.hitlist), 1, kMaxHitList,
                      "K closest hits kept per cone"));
  t.push_back(integer("--shadow-hitlist", kQuality, kRender, CT_FIELD(int, options.shadow_hitlist), 1, kMaxHitList,
                      "K closest occluders kept per shadow or ambient cone (these shade no hit; occluders past K "
                      "let light through)",
                      true));
  t.push_back(
      choice("--footprint", kQuality, CT_FIELD(Footprint, options.footprint), "Primary cone radius at the screen"));
  t.push_back(choice("--composite", kQuality, CT_FIELD(CompositeMethod, options.composite), "Hit-list compositing"));
  t.push_back(choice("--ray-precision", kQuality, CT_FIELD(RayPrecision, ray_precision), "Embree rays"));
  t.push_back(integer("--cylinder-segments", kQuality, kLoad, CT_FIELD(int, cylinder_segments), kMinCylinderSegments,
                      kMaxCylinderSegments, "Facets around tessellated NFF cylinders and cones"));
  t.push_back(flag("--no-surface-merge", kQuality, kRender, CT_FIELD(bool, options.surface_merge), true,
                   "Treat each facet of a tessellated cylinder or cone as a polygon of its own (default: the facets "
                   "of one cylinder that face the eye the same way are one hit, as the paper counts objects, shaded "
                   "once at the largest piece's point, and back facets that only its own front could show are "
                   "skipped)"));
  t.push_back(flag("--no-shadows", kQuality, kRender, CT_FIELD(bool, options.shadows), true,
                   "No shadows: every light reaches every point that faces it"));
  t.push_back(
      choice("--shadow", kQuality, CT_FIELD(ShadowMethod, shadow), "Shadows in cone mode (ray mode traces rays)"));
  t.push_back(integer("--shadow-rays", kQuality, kRender, CT_FIELD(int, options.shadow_rays), 1, kMaxSpp,
                      "Shadow rays per hit toward each spherical light, stratified over it (--mode ray, or "
                      "--shadow ray); point and directional lights take one"));
  t.push_back(
      integer("--bounces", kQuality, kRender, CT_FIELD(int, options.bounces), 0, kMaxBounces,
              "Secondary cones followed per path: mirror reflections (materials with reflect > 0; NFF: Ks) and "
              "refractions (transmittance > 0; NFF: T), each a cone whose spread follows the surface's "
              "curvature and the material's reflect_spread or transmit_spread (0: none)",
              true));
  t.push_back(
      integer("--bounce-rays", kQuality, kRender, CT_FIELD(int, options.bounce_rays), 1, kMaxSpp,
              "Ray mode: rays per reflection or refraction, spread over the reflect_spread (transmit_spread) a "
              "dull reflection (translucency) adds (one where it adds none)",
              true));
  t.push_back(real("--min-contribution", kQuality, kRender, CT_FIELD(double, options.min_contribution), 0.0, 1.0,
                   "Reflections and refractions are not followed where the product of the weights along their path "
                   "falls below this",
                   true));
  t.push_back(choice("--ambient", kQuality, CT_FIELD(AmbientMethod, options.ambient),
                     "Ambient light from the scene's \"ambient\" colour (a scene without one, or black, has none)"));
  t.push_back(integer("--ambient-cones", kQuality, kRender, CT_FIELD(int, options.ambient_cones), kMinAmbientCones,
                      kMaxAmbientCones,
                      "Ambient cones per hit (cone mode, --ambient cones): one around the normal and a ring, each "
                      "1/N of the cosine-weighted hemisphere"));
  t.push_back(integer("--ambient-rays", kQuality, kRender, CT_FIELD(int, options.ambient_rays), 1, kMaxSpp,
                      "Ambient rays per hit (ray mode, --ambient cones), cosine-weighted over the hemisphere, "
                      "stratified"));
  t.push_back(real("--ambient-distance", kQuality, kRender, CT_FIELD(double, options.ambient_distance), 0.0, 1e30,
                   "Occluders farther than this do not hide the ambient light (0: half the diagonal of the finite "
                   "shapes' bounds)"));
  t.push_back(flag("--no-phong-clamp", kQuality, kRender, CT_FIELD(bool, options.phong_clamp), true,
                   "Keep Phong exponents as given (default: clamp by the normal spread in the footprint)"));

  // What changes the speed only (the same image).
  t.push_back(choice("--accel", kAcceleration, CT_FIELD(AccelKind, accel), "Culling"));
  t.push_back(integer("--threads", kAcceleration, kRender, CT_FIELD(int, options.threads), 0, kMaxThreads,
                      "Worker threads (0: every core)"));
  t.push_back(choice("--driver", kAcceleration, CT_FIELD(Driver, options.driver),
                     "How cone and hybrid mode visit the pixels (the same image)"));
  // Kept for the scripts that predate --driver; resolve() turns it into the driver (false,
  // as the Python package may pass it with every default: --driver as given).
  t.push_back(flag("--warnock", kAcceleration, kRender, CT_FIELD(bool, warnock), false,
                   "Same as --driver warnock: Warnock screen subdivision, block cones prune candidate lists"));
  t.push_back(integer("--warnock-min-block", kAcceleration, kRender, CT_FIELD(int, options.warnock_options.min_block),
                      1, kMaxWarnockMinBlock, "Blocks this wide and high or smaller trace their pixels"));
  t.push_back(integer("--warnock-stop-unchanged", kAcceleration, kRender,
                      CT_FIELD(int, options.warnock_options.stop_unchanged), 0, kMaxWarnockStopUnchanged,
                      "Stop subdividing after this many levels that removed no candidate (0: never)"));
  t.push_back(flag("--no-warnock-opaque", kAcceleration, kRender,
                   CT_FIELD(bool, options.warnock_options.opaque_cover), true,
                   "Do not shrink a block's list to one opaque primitive covering it in front of the rest"));
  t.push_back(flag("--no-occlusion-cull", kAcceleration, kRender, CT_FIELD(bool, options.occlusion_cull), true,
                   "Test every candidate, also those hidden behind the hits found so far and those behind K "
                   "nearer hits (same image, slower; with --no-surface-merge, counts every primitive each cone "
                   "touches)"));
  t.push_back(flag("--no-depth-first", kAcceleration, kRender, CT_FIELD(bool, options.depth_first), true,
                   "Cull each primary cone over its whole depth at once (default: first up to the depth that "
                   "settled the previous cone, again over the whole depth only if that does not settle it; same "
                   "image)"));
  t.push_back(flag("--no-packets", kAcceleration, kRender, CT_FIELD(bool, options.packets), true,
                   "Cull each pixel's cone alone (default: with fat rays, the axis rays of 8 neighbouring pixels "
                   "traverse Embree's BVH as one packet; same image)"));

  t.push_back(text("--pixel", kDiagnostics, kCli, CT_FIELD(std::string, pixel),
                   "Render only pixel X,Y and print how it was computed"));
  return t;
}

#undef CT_FIELD

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

std::string OptionSpec::long_flag() const { return flags.substr(flags.rfind("--")); }

std::string OptionSpec::value_text(const OptionValue& v) const {
  std::ostringstream s;
  std::visit(
      [&s](const auto& x) {
    using T = std::decay_t<decltype(x)>;
    if constexpr (std::is_same_v<T, std::vector<std::string>>) {
      for (size_t i = 0; i < x.size(); ++i) s << (i ? " " : "") << x[i];
    } else if constexpr (std::is_same_v<T, bool>) {
      s << (x ? "true" : "false");
    } else {
      s << x;
    }
      },
      v);
  return s.str();
}

const std::vector<OptionSpec>& render_option_table() {
  static const std::vector<OptionSpec> table = make_table();
  return table;
}

const OptionSpec* find_option(std::string_view name) {
  for (const OptionSpec& o : render_option_table())
    if (o.name == name) return &o;
  return nullptr;
}

void set_option(RenderSettings& s, const OptionSpec& spec, const OptionValue& value, const std::string& shown,
                bool given) {
  const auto fail = [&](const std::string& why) { throw UsageError(shown + ": " + why); };
  switch (spec.type) {
    case OptionType::flag:
      if (!std::holds_alternative<bool>(value)) fail("expected true or false");
      break;
    case OptionType::integer: {
      if (!std::holds_alternative<long long>(value)) fail("expected an integer");
      const long long v = std::get<long long>(value);
      if (v < spec.min || v > spec.max)
        fail(std::to_string(v) + " is not in [" + spec.value_text(static_cast<long long>(spec.min)) + ", " +
             spec.value_text(static_cast<long long>(spec.max)) + "]");
      break;
    }
    case OptionType::real: {
      if (!std::holds_alternative<double>(value)) fail("expected a number");
      const double v = std::get<double>(value);
      if (!(v >= spec.min && v <= spec.max))
        fail(spec.value_text(v) + " is not in [" + spec.value_text(spec.min) + ", " + spec.value_text(spec.max) +
             "]");
      break;
    }
    case OptionType::choice: {
      if (!std::holds_alternative<std::string>(value)) fail("expected a name");
      const std::string& v = std::get<std::string>(value);
      if (std::find(spec.choices.begin(), spec.choices.end(), v) == spec.choices.end()) {
        std::string names;
        for (size_t i = 0; i < spec.choices.size(); ++i) names += (i ? ", " : "") + spec.choices[i];
        fail("'" + v + "' is not one of " + names);
      }
      break;
    }
    case OptionType::text:
      if (!std::holds_alternative<std::string>(value)) fail("expected a string");
      break;
    case OptionType::text_list:
      if (!std::holds_alternative<std::vector<std::string>>(value)) fail("expected a list of strings");
      break;
  }
  spec.set(s, value);
  if (given) s.given.insert(spec.name);
}

void apply_scene_defaults(const Scene& scene, RenderSettings& s) {
  for (const SceneRenderDefault& d : scene.render_defaults) {
    const auto fail = [&](const std::string& why) {
      throw SceneError({{d.loc, "render option " + io::quote(d.name) + ": " + why, d.line}});
    };
    const OptionSpec* spec = find_option(d.name);
    // The resolution is the camera's ("resolution"); what the CLI writes and prints, and
    // how the scene is loaded, are not the scene's to say.
    if (!spec || spec->scope != OptionScope::render || d.name == "res") {
      std::vector<std::string> names;
      for (const OptionSpec& o : render_option_table())
        if (o.scope == OptionScope::render && o.name != "res") names.push_back(o.name);
      const std::string guess = io::closest_name(d.name, names);
      fail(std::string(spec ? "not an option a scene sets" : "no such option") +
           (guess.empty() ? "" : "; did you mean '" + guess + "'?") +
           " (the options of `conetrace render --help`, "
           "'-' written '_'; the resolution is the camera's)");
    }
    if (s.given.count(spec->name)) continue;  // given explicitly: that wins
    OptionValue value = std::visit([](const auto& x) { return OptionValue(x); }, d.value);
    if (const long long* n = std::get_if<long long>(&d.value); n && spec->type == OptionType::real)
      value = static_cast<double>(*n);
    if (const double* x = std::get_if<double>(&d.value); x && spec->type == OptionType::integer)
      fail("expected an integer, got " + spec->value_text(*x));
    try {
      set_option(s, *spec, value, spec->long_flag(), false);
    } catch (const UsageError& e) {
      fail(e.what());
    }
  }
}

bool is_deep_path(const std::string& path) {
  return lower(std::filesystem::path(path).filename().string()).ends_with(".deep.exr");
}

void resolve(RenderSettings& s) {
  RenderOptions& o = s.options;
  o.shadow_method = o.mode == RenderMode::ray ? ShadowMethod::ray : s.shadow;
  o.deep = s.deep || std::any_of(s.outputs.begin(), s.outputs.end(), is_deep_path);
  if (s.warnock) {
    if (s.given.count("driver") && o.driver != Driver::warnock)
      throw UsageError(std::string("--warnock is --driver warnock, not --driver ") + name_of(o.driver));
    o.driver = Driver::warnock;
  }
  if (o.mode == RenderMode::ray && o.driver == Driver::warnock)
    throw UsageError(std::string(s.warnock ? "--warnock" : "--driver warnock") +
                     " applies to --mode cone and hybrid only");
}

void check_mode_options(const RenderSettings& s) {
  const RenderOptions& o = s.options;
  if (s.given.count("spp") && o.mode != RenderMode::ray)
    throw UsageError(o.mode == RenderMode::hybrid
                         ? "--spp applies to --mode ray only (hybrid mode takes --target-error and --hybrid-max-spp)"
                         : "--spp applies to --mode ray only");
  for (const char* name : {"target_error", "hybrid_max_spp"})
    if (s.given.count(name) && o.mode != RenderMode::hybrid)
      throw UsageError(find_option(name)->long_flag() + " applies to --mode hybrid only");
  if (o.deep && o.mode != RenderMode::cone)
    throw UsageError(std::string(s.deep ? "--deep" : "a .deep.exr output") +
                     " needs --mode cone: a deep sample is a hit-list entry, and ray mode keeps no hit list");
  if (s.given.count("shadow") && o.mode == RenderMode::ray)
    throw UsageError("--shadow applies to --mode cone only (ray mode traces --shadow-rays rays)");
}

}  // namespace ct::api
