// Everything `conetrace render` can be told, declared once: the table of its options (name,
// type, default, help, range or choices, and how each sets RenderSettings). The CLI registers
// its flags from this table (tools/conetrace/render_command.cpp) and the Python package turns
// each entry into a keyword of the same name and default (tools/python/), so an option added
// here appears in both with no other code.
#pragma once

#include <functional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "accel/accel.h"
#include "core/limits.h"
#include "shading/render_options.h"

namespace ct {
struct Scene;
}

namespace ct::api {

// Bad input that is not the scene's: an option's value or a combination of them (the CLI's
// exit code 2, the package's conetrace.UsageError).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What one run is asked to do. `options` is what the render runs with once resolve() has
// derived the fields that depend on others; the rest sets the accelerator, the scene's
// loading and, for the CLI alone, what it writes.
struct RenderSettings {
  RenderOptions options;
  AccelKind accel = AccelKind::automatic;
  RayPrecision ray_precision = RayPrecision::exact;
  ShadowMethod shadow = ShadowMethod::cone;  // --shadow as given (ray mode always traces rays)
  bool warnock = false;                      // --warnock: --driver warnock (resolve())
  std::string res;                           // WIDTHxHEIGHT; "" = the scene's
  long long max_rays = kDefaultMaxRays;
  // Loading the scene.
  int cylinder_segments = 16;
  std::string max_memory;  // "" = default_memory_limit(); also bounds the render
  std::vector<std::string> defines;
  // The CLI's own: outputs and what it prints.
  std::vector<std::string> outputs;
  std::string stats_path;
  bool deep = false;
  bool quiet = false;
  bool no_partial = false;
  std::string pixel;
  // The names (OptionSpec::name) of the options given explicitly: some apply to one mode only.
  std::set<std::string> given;
};

// Where an option acts: on the render (Python: a keyword of render()), on the scene's
// loading (a keyword of load()), or in the CLI alone (outputs, printing, one pixel's trace).
enum class OptionScope { render, load, cli };
enum class OptionType { flag, integer, real, choice, text, text_list };
using OptionValue = std::variant<bool, long long, double, std::string, std::vector<std::string>>;

struct OptionSpec {
  std::string name;   // the long flag without its dashes, '-' as '_': "shadow_hitlist"
  std::string flags;  // CLI11's spelling: "--shadow-hitlist", "-o,--output"
  std::string group;  // the --help group
  OptionScope scope = OptionScope::render;
  OptionType type = OptionType::flag;
  std::string help;
  // Integer and real options: the range checked (CLI11's Range).
  double min = 0, max = 0;
  // Choices: the names a value may take.
  std::vector<std::string> choices;
  bool show_default = false;  // --help prints =DEFAULT after the type
  std::function<void(RenderSettings&, const OptionValue&)> set;
  std::function<OptionValue(const RenderSettings&)> get;

  // The long flag, "--shadow-hitlist": what messages name.
  std::string long_flag() const;
  OptionValue default_value() const { return get(RenderSettings{}); }
  // The value as --help prints it after '=' ("32", "0.01").
  std::string value_text(const OptionValue& v) const;
};

// Every option of `conetrace render` but its scene, in the order --help lists them.
const std::vector<OptionSpec>& render_option_table();
const OptionSpec* find_option(std::string_view name);

// Checks `value` against the spec (type, range, choices) and sets it; records the name as
// given (unless `given` is false: a scene's default). Throws UsageError naming the option in
// the caller's spelling (`shown`).
void set_option(RenderSettings& s, const OptionSpec& spec, const OptionValue& value, const std::string& shown,
                bool given = true);

// Sets the render options the scene asks for (its JSON "render" block) that were not given
// explicitly. Throws SceneError at the value (file:line:col) for a name that is no render
// option (or is "res": the camera's) and for a value the option does not take. Then
// resolve() again.
void apply_scene_defaults(const Scene& scene, RenderSettings& s);

// An output named NAME.deep.exr is a deep EXR.
bool is_deep_path(const std::string& path);

// Derives what depends on several options (ray mode's shadows, a deep output); refuses
// --driver warnock outside cone and hybrid mode (UsageError).
void resolve(RenderSettings& s);
// Refuses the options given for the other mode: --spp in cone mode, --shadow in ray mode, a
// deep output in ray mode (UsageError). After resolve().
void check_mode_options(const RenderSettings& s);

}  // namespace ct::api
