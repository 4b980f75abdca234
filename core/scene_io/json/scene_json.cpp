// JSON scene reader, part 1: the document, params and -D overrides, camera, background,
// materials and lights, and the typed accessors every part uses. Shapes are in
// scene_json_shapes.cpp. The format: scenes/FORMAT.md, scenes/scene.schema.json.
#include <algorithm>
#include <cmath>

#include "core/limits.h"
#include "core/scene_io/json/scene_json_reader.h"
#include "core/scene_io/scene_loaders.h"
#include "core/scene_io/scene_ranges.h"

namespace ct {
namespace scene_json {

using json::Kind;
using json::Value;

bool is_identifier(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  for (size_t i = 0; i < s.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const bool alpha = std::isalpha(c) || c == '_';
    if (!(alpha || (i > 0 && std::isdigit(c)))) return false;
  }
  return true;
}

bool is_param_reference(const std::string& s) { return s.size() >= 2 && s[0] == '$' && is_identifier(s.substr(1)); }

// "a string 'abc'", "an array", ... for "expected X, got Y".
static std::string describe(const Value& v) {
  if (v.is(Kind::string)) return "the string " + io::quote(v.string);
  if (v.is(Kind::number) || v.is(Kind::boolean)) return json::to_text(v);
  return json::kind_name(v.kind);
}

Reader::Reader(const io::TextFile& file, const SceneLoadOptions& options) : file_(file), options_(options) {}

void Reader::fail(const SourceLoc& loc, std::string message) const {
  const bool ours = loc.file == file_.path;
  throw FieldError{{loc, std::move(message), ours ? line_text(loc.line, loc.col) : SourceLine()}};
}

std::string Reader::define_prefix(const Value& v) const {
  auto from_define = [&](const Value& x) -> std::string {
    if (!x.is(Kind::string) || !is_param_reference(x.string)) return {};
    const auto it = params_.find(x.string.substr(1));
    if (it == params_.end() || !it->second.override_value) return {};
    return "-D " + it->first + "=" + it->second.override_text + ": ";
  };
  std::string prefix = from_define(v);
  for (size_t i = 0; prefix.empty() && i < v.items.size(); ++i) prefix = from_define(v.items[i]);
  for (size_t i = 0; prefix.empty() && i < v.members.size(); ++i) prefix = define_prefix(v.members[i].value);
  return prefix;
}

void Reader::fail_value(const Value& v, std::string message) const { fail(v.loc, define_prefix(v) + message); }

void Reader::check_keys(const Value& obj, const std::vector<std::string>& valid, const std::string& what) {
  for (const json::Member& m : obj.members) {
    bool known = false;
    for (const std::string& k : valid) known = known || k == m.key;
    if (known) continue;
    const std::string guess = io::closest_name(m.key, valid);
    sink_.error(m.key_loc,
                "unknown key " + io::quote(m.key) + " in " + what +
                    (guess.empty() ? "" : "; did you mean '" + guess + "'?") +
                    "; valid keys: " + io::join_names(valid),
                line_text(m.key_loc.line, m.key_loc.col));
  }
}

const Value& Reader::require_object(const Value& v, const std::string& what) const {
  if (!v.is(Kind::object)) fail(v.loc, "expected an object for " + what + ", got " + describe(v));
  return v;
}

const Value& Reader::require_key(const Value& obj, const char* key, const std::string& what) const {
  const Value* v = obj.find(key);
  if (!v) fail(obj.loc, what + " lacks the required key '" + key + "'");
  return *v;
}

Resolved Reader::resolve(const Value& v) {
  if (!v.is(Kind::string) || !is_param_reference(v.string)) return {&v, {}};
  const std::string name = v.string.substr(1);
  auto it = params_.find(name);
  if (it == params_.end()) {
    std::vector<std::string> names;
    for (const auto& [n, p] : params_) names.push_back(n);
    fail(v.loc, "undefined param " + io::quote(v.string) +
                    (names.empty() ? std::string("; the scene declares no params")
                                   : "; declared params: " + io::join_names(names)));
  }
  Param& p = it->second;
  p.used = true;
  const Value* value = p.override_value ? &*p.override_value : p.declared;
  const std::string origin = p.override_value ? "set by -D " + name + "=" + p.override_text
                                              : "declared at " + p.loc.str();
  return {value, " (from " + v.string + " = " + json::to_text(*value) + ", " + origin + ")"};
}

double Reader::number(const Value& v, const std::string& what) {
  const Resolved r = resolve(v);
  if (!r.value->is(Kind::number))
    fail(v.loc, "expected a number for the " + what + ", got " + describe(*r.value) + r.via);
  return r.value->number;  // always finite: the JSON reader rejects NaN and overflow
}

double Reader::number_key(const Value& obj, const char* key, const std::string& what,
                          std::optional<double> fallback) {
  const Value* found = obj.find(key);
  if (!found && fallback) return *fallback;
  const Value* v = found ? found : &require_key(obj, key, what);
  return number(*v, what + " " + key);
}

Vec3 Reader::vec3(const Value& v, const std::string& what) {
  const Resolved r = resolve(v);
  const Value& a = *r.value;
  if (!a.is(Kind::array) || a.items.size() != 3)
    fail(v.loc, "expected an array of 3 numbers for the " + what + ", got " +
                    (a.is(Kind::array) ? "an array of " + std::to_string(a.items.size()) : describe(a)) + r.via);
  double xyz[3];
  for (size_t i = 0; i < 3; ++i) {
    const Value& e = a.items[i];
    // Literal numbers are the hot path (big polygon lists): no message strings for them.
    xyz[i] = e.is(Kind::number) ? e.number : number(e, what + "[" + std::to_string(i) + "]");
  }
  return {xyz[0], xyz[1], xyz[2]};
}

Vec3 Reader::vec3_key(const Value& obj, const char* key, const std::string& what, std::optional<Vec3> fallback) {
  const Value* found = obj.find(key);
  if (!found && fallback) return *fallback;
  const Value* v = found ? found : &require_key(obj, key, what);
  return vec3(*v, what + " " + key);
}

Vec3 Reader::point_key(const Value& obj, const char* key, const std::string& what, std::optional<Vec3> fallback) {
  const Vec3 p = vec3_key(obj, key, what, fallback);
  if (!within_coordinate_range(p))  // a fallback is always in range: the key is there
    fail_value(*obj.find(key), "the " + what + " " + key + " " + json::to_text(*resolve(*obj.find(key)).value) +
                                   " is out of range: " + kCoordinateRangeReason);
  return p;
}

double Reader::size_key(const Value& obj, const char* key, const std::string& what, std::optional<double> fallback) {
  const double x = number_key(obj, key, what, fallback);
  if (!within_coordinate_range(x))
    fail_value(*obj.find(key), "the " + what + " " + key + " " + json::to_text(*resolve(*obj.find(key)).value) +
                                   " is out of range: " + kCoordinateRangeReason);
  return x;
}

Vec3 Reader::color(const Value& v, const std::string& what) {
  const Vec3 c = vec3(v, what);
  for (int i = 0; i < 3; ++i)
    if (!(c[i] >= 0 && c[i] <= kMaxColorValue))
      fail_value(v,
                 "the " + what + " " + json::to_text(*resolve(v).value) + " is out of range: " + kColorRangeReason);
  return c;
}

Vec3 Reader::color_key(const Value& obj, const char* key, const std::string& what, Vec3 fallback) {
  const Value* v = obj.find(key);
  return v ? color(*v, what + " " + key) : fallback;
}

bool Reader::boolean_key(const Value& obj, const char* key, const std::string& what, bool fallback) {
  const Value* v = obj.find(key);
  if (!v) return fallback;
  const Resolved r = resolve(*v);
  if (!r.value->is(Kind::boolean))
    fail(v->loc, "expected true or false for the " + what + " " + key + ", got " + describe(*r.value) + r.via);
  return r.value->boolean;
}

std::string Reader::string_key(const Value& obj, const char* key, const std::string& what,
                               std::optional<std::string> fallback) {
  const Value* found = obj.find(key);
  if (!found && fallback) return *fallback;
  const Value* v = found ? found : &require_key(obj, key, what);
  const Resolved r = resolve(*v);
  if (!r.value->is(Kind::string))
    fail(v->loc, "expected a string for the " + what + " " + key + ", got " + describe(*r.value) + r.via);
  return r.value->string;
}

uint32_t Reader::material_key(const Value& obj, const std::string& what) {
  const Value* v = obj.find("material");
  if (!v) {
    if (default_material_ < 0) {
      Material m;  // white, kd = 1; a name no user material can clash with in meaning
      m.name = "<default>";
      m.loc = {file_.path, 0, 0};
      default_material_ = static_cast<int>(scene_.materials.size());
      scene_.materials.push_back(m);
      material_used_.push_back(true);
    }
    return static_cast<uint32_t>(default_material_);
  }
  const std::string name = string_key(obj, "material", what);
  auto it = materials_.find(name);
  if (it == materials_.end()) {
    std::vector<std::string> names;
    for (const auto& [n, i] : materials_) names.push_back(n);
    const std::string guess = io::closest_name(name, names);
    fail(v->loc, "unknown material " + io::quote(name) + " in " + what +
                     (guess.empty() ? "" : "; did you mean '" + guess + "'?") +
                     (names.empty() ? std::string("; the scene defines no materials")
                                    : "; defined materials: " + io::join_names(names)));
  }
  material_used_[it->second] = true;
  return it->second;
}

void Reader::read_params(const Value& root) {
  const Value* ps = root.find("params");
  if (!ps) return;
  require_object(*ps, "params");
  for (const json::Member& m : ps->members) {
    if (!is_identifier(m.key)) {
      sink_.error(m.key_loc,
                  "param name " + io::quote(m.key) +
                      " is not an identifier (letters, digits, _; not starting "
                      "with a digit; at most 64 characters)",
                  line_text(m.key_loc.line, m.key_loc.col));
      continue;
    }
    const Value& v = m.value;
    bool ok = v.is(Kind::number) || v.is(Kind::boolean) || (v.is(Kind::string) && !is_param_reference(v.string));
    if (v.is(Kind::array)) {
      ok = true;
      for (const Value& e : v.items) ok = ok && e.is(Kind::number);
    }
    if (!ok) {
      sink_.error(v.loc,
                  "param '" + m.key +
                      "' must be a number, a string (not a $reference), "
                      "a boolean or an array of numbers, got " +
                      describe(v),
                  line_text(v.loc.line, v.loc.col));
      continue;
    }
    params_[m.key] = Param{&v, m.key_loc, std::nullopt, {}, false};
  }
}

void Reader::apply_defines(const Value& root) {
  const Value* ps = root.find("params");
  const SourceLoc where = ps ? ps->loc : root.loc;
  for (const auto& [key, text] : options_.defines) {
    auto it = params_.find(key);
    if (it == params_.end()) {
      std::vector<std::string> names;
      for (const auto& [n, p] : params_) names.push_back(n);
      sink_.error(where,
                  "-D " + key + "=" + text + " names no declared param" +
                      (names.empty() ? std::string("; the scene declares no params")
                                     : "; declared params: " + io::join_names(names)),
                  line_text(where.line, where.col));
      continue;
    }
    // The text is JSON if it parses as JSON (2, [0,1,2], true, "s"), else a plain string.
    Value v;
    try {
      v = json::parse(text, std::make_shared<const std::string>("-D " + key));
    } catch (const SceneError&) {
      v = Value{};
      v.kind = Kind::string;
      v.string = text;
      v.loc = {std::make_shared<const std::string>("-D " + key), 1, 1};
    }
    bool ok = v.is(Kind::number) || v.is(Kind::boolean) || v.is(Kind::string);
    if (v.is(Kind::array)) {
      ok = true;
      for (const Value& e : v.items) ok = ok && e.is(Kind::number);
    }
    if (!ok) {
      sink_.error(where,
                  "-D " + key + "=" + text +
                      ": a param value must be a number, a "
                      "string, a boolean or an array of numbers",
                  line_text(where.line, where.col));
      continue;
    }
    Param& p = it->second;
    scene_.warnings.push_back("-D " + key + "=" + text + " overrides " + key + " = " + json::to_text(*p.declared) +
                              " at " + p.loc.str());
    p.override_value = std::move(v);
    p.override_text = text;
  }
}

void Reader::read_camera(const Value& v) {
  const std::string what = "the camera";
  require_object(v, what);
  check_keys(v, {"from", "at", "up", "fov_deg", "fov_convention", "resolution", "hither"}, what);
  CameraSpec& c = scene_.camera;
  c.loc = v.loc;
  c.from = point_key(v, "from", "camera");
  c.at = point_key(v, "at", "camera");
  c.up = point_key(v, "up", "camera", Vec3{0, 0, 1});
  c.fov_deg = number_key(v, "fov_deg", "camera", 45.0);
  if (!(c.fov_deg > 0 && c.fov_deg < 180))
    fail_value(*v.find("fov_deg"),
               "the camera fov_deg must be in (0, 180), got " + json::to_text(*resolve(*v.find("fov_deg")).value));
  const std::string conv = string_key(v, "fov_convention", "camera", "image_edges");
  if (conv == "image_edges") c.fov_convention = FovConvention::image_edges;
  else if (conv == "pixel_centers")
    c.fov_convention = FovConvention::pixel_centers;
  else
    fail(v.find("fov_convention")->loc,
         "the camera fov_convention must be \"image_edges\" or "
         "\"pixel_centers\", got " +
             io::quote(conv));
  c.width = c.height = 512;
  if (const Value* res = v.find("resolution")) {
    const Resolved r = resolve(*res);
    if (!r.value->is(Kind::array) || r.value->items.size() != 2)
      fail(res->loc, "expected [width, height] for the camera resolution, got " + describe(*r.value) + r.via);
    int* dims[2] = {&c.width, &c.height};
    for (int i = 0; i < 2; ++i) {
      const Value& e = r.value->items[static_cast<size_t>(i)];
      const double d = number(e, i ? "camera resolution height" : "camera resolution width");
      if (!(d >= 1 && d <= kMaxImageSide && d == std::floor(d)))
        fail(e.loc, define_prefix(*res) + define_prefix(e) + "the camera resolution " + (i ? "height" : "width") +
                        " must be an integer 1.." + std::to_string(kMaxImageSide) + ", got " +
                        json::to_text(*resolve(e).value) + r.via);
      *dims[i] = static_cast<int>(d);
    }
    c.resolution_loc = res->loc;
  }
  c.hither = size_key(v, "hither", "camera", 0.0);
  if (c.hither < 0) fail_value(*v.find("hither"), "the camera hither must be >= 0");
  // from, at and up are in range (point_key): these tests cannot overflow.
  const Vec3 dir = c.at - c.from;
  if (!(length(dir) > 0)) fail(v.loc, "the camera's from and at coincide: no view direction");
  if (!(length(cross(dir, c.up)) > 1e-12 * length(dir) * length(c.up)))
    fail(v.find("up") ? v.find("up")->loc : v.loc,
         "the camera up vector is zero or parallel to the view direction" +
             std::string(v.find("up") ? "" : " (the default up is [0, 0, 1])"));
}

// kd, ks: in the colour range (core/scene_io/scene_ranges.h).
static void require_coefficient(Reader& r, const Value& obj, const char* key, double x, const std::string& what) {
  if (!(x >= 0 && x <= kMaxColorValue))
    r.fail_value(*obj.find(key), "the " + what + " " + key + " " + json::to_text(*r.resolve(*obj.find(key)).value) +
                                     " is out of range: " + kColorRangeReason);
}

static void require_nonnegative(Reader& r, const Value& obj, const char* key, double x, const std::string& what) {
  if (x < 0) r.fail_value(*obj.find(key), "the " + what + " " + key + " must be >= 0");
}

// "render": {"bounces": 4, ...}: option names and literal values, kept as written; which
// names exist and what each accepts is the render settings' to check (apply_scene_defaults),
// where the message still points here.
void Reader::read_render_defaults(const Value& v) {
  require_object(v, "render");
  for (const json::Member& m : v.members) {
    SceneRenderDefault d;
    d.name = m.key;
    std::replace(d.name.begin(), d.name.end(), '-', '_');
    if (m.value.is(Kind::boolean)) d.value = m.value.boolean;
    else if (m.value.is(Kind::number) && std::floor(m.value.number) == m.value.number &&
             std::fabs(m.value.number) < 9e15)
      d.value = static_cast<long long>(m.value.number);  // 4 and 4.0 alike, as for "resolution"
    else if (m.value.is(Kind::number))
      d.value = m.value.number;
    else if (m.value.is(Kind::string))
      d.value = m.value.string;
    else
      fail(m.value.loc, "expected a number, true/false or a name for render option " + io::quote(m.key) + ", got " +
                            describe(m.value));
    d.loc = m.value.loc;
    d.line = line_text(m.value.loc.line, m.value.loc.col);
    scene_.render_defaults.push_back(std::move(d));
  }
}

void Reader::read_materials(const Value& v) {
  require_object(v, "materials");
  for (const json::Member& m : v.members) {
    const std::string what = "material '" + m.key + "'";
    try {
      const Value& o = require_object(m.value, what);
      check_keys(o,
                 {"color", "kd", "ks", "shine", "reflect", "reflect_spread", "transmittance", "transmit_spread",
                  "ior", "emission", "texture"},
                 what);
      Material mat;
      mat.name = m.key;
      mat.loc = m.key_loc;
      mat.color = color_key(o, "color", what);
      mat.emission = color_key(o, "emission", what, Vec3{0, 0, 0});
      mat.checker = read_texture(o, what);
      mat.kd = number_key(o, "kd", what, 1.0);
      require_coefficient(*this, o, "kd", mat.kd, what);
      mat.ks = number_key(o, "ks", what, 0.0);
      require_coefficient(*this, o, "ks", mat.ks, what);
      mat.shine = number_key(o, "shine", what, 1.0);
      require_nonnegative(*this, o, "shine", mat.shine, what);
      mat.reflect = number_key(o, "reflect", what, 0.0);
      // A fraction of the light, as transmittance is: above 1 a path between mirrors would
      // gain at every bounce, to infinity within --bounces.
      if (!(mat.reflect >= 0 && mat.reflect <= 1))
        fail_value(*o.find("reflect"), "the " + what + " reflect must be in [0, 1]");
      mat.reflect_spread = number_key(o, "reflect_spread", what, 0.0);
      if (!(mat.reflect_spread >= 0 && mat.reflect_spread <= kMaxReflectSpread))
        fail_value(*o.find("reflect_spread"), "the " + what + " reflect_spread must be in [0, 1.5] (radians)");
      mat.transmittance = number_key(o, "transmittance", what, 0.0);
      if (mat.transmittance < 0 || mat.transmittance > 1)
        fail_value(*o.find("transmittance"), "the " + what + " transmittance must be in [0, 1]");
      mat.transmit_spread = number_key(o, "transmit_spread", what, 0.0);
      if (!(mat.transmit_spread >= 0 && mat.transmit_spread <= kMaxReflectSpread))
        fail_value(*o.find("transmit_spread"), "the " + what + " transmit_spread must be in [0, 1.5] (radians)");
      mat.ior = number_key(o, "ior", what, 1.0);
      if (!(mat.ior > 0)) fail_value(*o.find("ior"), "the " + what + " ior must be > 0");
      materials_[m.key] = static_cast<uint32_t>(scene_.materials.size());
      scene_.materials.push_back(std::move(mat));
      material_used_.push_back(false);
    } catch (const FieldError& e) {
      sink_.error(e.diag.loc, e.diag.message, e.diag.source_line);
    }
  }
}

// The "texture" of a material: {"type": "checker", "colors": [[r, g, b], [r, g, b]], "size": s}.
// Its "type", like a shape's, is never a "$param".
std::optional<CheckerTexture> Reader::read_texture(const Value& material, const std::string& what) {
  const Value* tv = material.find("texture");
  if (!tv) return std::nullopt;
  const std::string tw = what + " texture";
  require_object(*tv, tw);
  check_keys(*tv, {"type", "colors", "size"}, "the " + tw);
  const Value& type = require_key(*tv, "type", tw);
  if (!type.is(Kind::string) || type.string != "checker")
    fail(type.loc, "unknown texture type " + describe(type) + " in " + what + "; valid types: checker");
  CheckerTexture t;
  const Value& cv = require_key(*tv, "colors", tw);
  const Resolved r = resolve(cv);
  if (!r.value->is(Kind::array) || r.value->items.size() != 2)
    fail(cv.loc, "expected an array of 2 colours [[r, g, b], [r, g, b]] for the " + tw + " colors, got " +
                     (r.value->is(Kind::array) ? "an array of " + std::to_string(r.value->items.size())
                                               : describe(*r.value)) +
                     r.via);
  for (size_t i = 0; i < 2; ++i) t.colors[i] = color(r.value->items[i], tw + " colors[" + std::to_string(i) + "]");
  t.size = size_key(*tv, "size", tw, 1.0);
  if (!(t.size > 0))
    fail_value(*tv->find("size"), "the " + tw + " size must be > 0 (world units a square), got " +
                                      json::to_text(*resolve(*tv->find("size")).value));
  return t;
}

// A light's strength: `intensity` (point and directional lights, default 1), `radiance`
// (spherical lights) or `power` (point and spherical lights, in the scene's units: a point
// light of power P has intensity P / (4 pi) and falls off as 1/d^2; a sphere of radius R
// and power P has radiance P / (4 pi^2 R^2)). One of them at most; a sphere needs one.
static const char* const kStrengthKeys[] = {"intensity", "radiance", "power"};

void Reader::read_lights(const Value& v) {
  if (!v.is(Kind::array)) fail(v.loc, "expected an array for lights, got " + describe(v));
  for (size_t i = 0; i < v.items.size(); ++i) {
    const std::string what = "lights[" + std::to_string(i) + "]";
    try {
      const Value& o = require_object(v.items[i], what);
      const Value& type = require_key(o, "type", what);
      const std::string t = type.is(Kind::string) ? type.string : "";
      Light l;
      l.loc = o.loc;
      std::vector<std::string> keys = {"type", "color", "shadows"};
      if (t == "point") {
        keys.insert(keys.end(), {"position", "intensity", "power"});
      } else if (t == "directional") {
        l.type = LightType::directional;
        keys.insert(keys.end(), {"direction", "intensity"});
      } else if (t == "sphere") {
        l.type = LightType::sphere;
        keys.insert(keys.end(), {"position", "radius", "radiance", "power", "visible"});
      } else {
        fail(type.loc,
             "unknown light type " + describe(type) + " in " + what + "; valid types: point, directional, sphere");
      }
      check_keys(o, keys, what);
      if (l.type == LightType::directional) {
        const Vec3 d = vec3_key(o, "direction", what);
        const double len = length(d);
        if (!(len > 0) || !std::isfinite(len))
          fail_value(*o.find("direction"), "the " + what + " direction is zero (or overflows): it has no direction");
        l.direction = unit_direction(d, len);
      } else {
        l.position = point_key(o, "position", what);
      }
      if (l.type == LightType::sphere) {
        l.radius = size_key(o, "radius", what);
        if (!(l.radius > 0)) fail_value(*o.find("radius"), "the " + what + " radius must be > 0");
      }
      const char* strength = nullptr;
      for (const char* k : kStrengthKeys) {
        if (!o.find(k)) continue;
        if (strength) fail(o.find(k)->loc, "the " + what + " has both " + strength + " and " + k + ": give one");
        strength = k;
      }
      if (!strength && l.type == LightType::sphere)
        fail(o.loc, "the " + what + " (a sphere) needs its radiance or its power");
      double scale = 1.0;
      if (strength) {
        scale = number_key(o, strength, what);
        require_coefficient(*this, o, strength, scale, what);
      }
      const std::string s = strength ? strength : "intensity";
      if (s == "power" && l.type == LightType::point) {
        scale /= 4.0 * M_PI;
        l.falloff = true;
      } else if (s == "power") {
        scale /= 4.0 * M_PI * M_PI * l.radius * l.radius;
      }
      l.color = color_key(o, "color", what) * scale;
      for (int c = 0; c < 3; ++c)
        if (!(l.color[c] <= kMaxColorValue))
          fail_value(o, "the " + what + " color times its " + s + " is out of range: " + kColorRangeReason);
      l.casts_shadows = boolean_key(o, "shadows", what, true);
      if (l.type == LightType::sphere) l.visible = boolean_key(o, "visible", what, true);
      scene_.lights.push_back(l);
    } catch (const FieldError& e) {
      sink_.error(e.diag.loc, e.diag.message, e.diag.source_line);
    }
  }
}

void Reader::report_unused() {
  for (const auto& [name, p] : params_)
    if (!p.used && !p.override_value) scene_.warnings.push_back(p.loc.str() + ": param '" + name + "' is never used");
  for (const auto& [name, i] : materials_)
    if (!material_used_[i])
      scene_.warnings.push_back(scene_.materials[i].loc.str() + ": material '" + name + "' is never used");
}

Scene Reader::read() {
  scene_.path = *file_.path;
  const uint64_t file_bytes = file_.data.capacity();
  const Value root = json::parse(file_.data, file_.path,
                                 options_.max_memory > file_bytes ? options_.max_memory - file_bytes : 0);
  if (!root.is(Kind::object))
    io::fail(root.loc, "a scene is a JSON object, got " + describe(root), line_text(root.loc.line, root.loc.col));
  auto section = [&](auto&& body) {
    try {
      body();
    } catch (const FieldError& e) {
      sink_.error(e.diag.loc, e.diag.message, e.diag.source_line);
    }
  };
  check_keys(root,
             {"$schema", "conetrace_scene", "params", "camera", "render", "background", "ambient", "materials",
              "lights", "shapes"},
             "the scene");
  section([&] {
    const Value& version = require_key(root, "conetrace_scene", "the scene (format version 1)");
    if (!version.is(Kind::number) || version.number != 1)
      fail(version.loc, "unsupported conetrace_scene version " + describe(version) + "; this build reads version 1");
  });
  section([&] {
    // "$schema" lets editors find scenes/scene.schema.json; the loader only checks its type.
    const Value* schema = root.find("$schema");
    if (schema && !schema->is(Kind::string))
      fail(schema->loc, "expected a string for $schema, got " + describe(*schema));
  });
  section([&] { read_params(root); });
  section([&] { apply_defines(root); });
  section([&] { read_camera(require_key(root, "camera", "the scene")); });
  section([&] {
    if (const Value* r = root.find("render")) read_render_defaults(*r);
  });
  section([&] {
    const Vec3 b = root.find("background") ? color_key(root, "background", "scene") : Vec3{0, 0, 0};
    scene_.background = b;
    scene_.background_loc = root.find("background") ? root.find("background")->loc : root.loc;
  });
  section([&] {
    const Value* a = root.find("ambient");
    if (!a) return;
    require_object(*a, "ambient");
    check_keys(*a, {"color"}, "ambient");
    scene_.ambient = color(require_key(*a, "color", "ambient"), "ambient color");
  });
  section([&] {
    if (const Value* m = root.find("materials")) read_materials(*m);
  });
  section([&] {
    if (const Value* l = root.find("lights")) read_lights(*l);
  });
  section([&] { read_shapes(require_key(root, "shapes", "the scene")); });
  sink_.throw_if_any();
  report_unused();
  scene_.add_light_emitters();
  if (scene_.lights.empty()) scene_.warnings.push_back(*file_.path + ": the scene has no lights");
  if (scene_.prim_count() == 0) scene_.warnings.push_back(*file_.path + ": the scene has no shapes");
  scene_.finalize();
  return std::move(scene_);
}

}  // namespace scene_json

Scene load_json_scene(const io::TextFile& file, const SceneLoadOptions& options) {
  return scene_json::Reader(file, options).read();
}

}  // namespace ct
