// The JSON scene reader's shared state (scene_json.cpp: document, params, camera,
// materials, lights; scene_json_shapes.cpp: shapes). Internal to ct_scene_io. The format
// is documented in scenes/FORMAT.md and scenes/scene.schema.json.
#pragma once

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/scene.h"
#include "core/scene_io/json/json_reader.h"
#include "core/scene_io/scene_io_text.h"

namespace ct::scene_json {

// One problem with one entity; the entity loops record it and go on with the next entity.
struct FieldError {
  Diagnostic diag;
};

// A value after "$name" substitution, with where it came from for messages.
struct Resolved {
  const json::Value* value;
  std::string via;  // "" or " (from $r = ... declared at f:l:c)"
};

class Reader {
 public:
  Reader(const io::TextFile& file, const SceneLoadOptions& options);
  Scene read();

  // --- used by the shape readers ---
  [[noreturn]] void fail(const SourceLoc& loc, std::string message) const;
  // "-D name=text: " when a -D override supplied `v` (or an element of it, or, for an
  // object, one of its members' values), else "": a bad value the user typed on the
  // command line must not look as if it were in the file.
  std::string define_prefix(const json::Value& v) const;
  // fail() at v's location, with define_prefix(v).
  [[noreturn]] void fail_value(const json::Value& v, std::string message) const;
  // Unknown keys are errors (recorded, not thrown) that list the valid ones.
  void check_keys(const json::Value& obj, const std::vector<std::string>& valid, const std::string& what);
  const json::Value& require_object(const json::Value& v, const std::string& what) const;
  const json::Value& require_key(const json::Value& obj, const char* key, const std::string& what) const;
  Resolved resolve(const json::Value& v);
  double number(const json::Value& v, const std::string& what);
  double number_key(const json::Value& obj, const char* key, const std::string& what,
                    std::optional<double> fallback = std::nullopt);
  Vec3 vec3(const json::Value& v, const std::string& what);
  Vec3 vec3_key(const json::Value& obj, const char* key, const std::string& what,
                std::optional<Vec3> fallback = std::nullopt);
  // The same, range-checked where they are read (core/scene_io/scene_ranges.h), so that an error
  // points at the key and says when -D supplied the value; the check after loading
  // covers every format again.
  Vec3 point_key(const json::Value& obj, const char* key, const std::string& what,
                 std::optional<Vec3> fallback = std::nullopt);
  double size_key(const json::Value& obj, const char* key, const std::string& what,
                  std::optional<double> fallback = std::nullopt);
  Vec3 color(const json::Value& v, const std::string& what);
  Vec3 color_key(const json::Value& obj, const char* key, const std::string& what, Vec3 fallback = {1, 1, 1});
  bool boolean_key(const json::Value& obj, const char* key, const std::string& what, bool fallback);
  std::string string_key(const json::Value& obj, const char* key, const std::string& what,
                         std::optional<std::string> fallback = std::nullopt);
  // The "material" key (optional): an index into scene.materials.
  uint32_t material_key(const json::Value& obj, const std::string& what);

  Scene& scene() { return scene_; }
  const SceneLoadOptions& options() const { return options_; }
  const io::TextFile& file() const { return file_; }
  SourceLine line_text(int line, int col) const { return io::line_number_text(file_.data, line, col); }
  DiagnosticSink& sink() { return sink_; }

 private:
  struct Param {
    const json::Value* declared = nullptr;  // in the document
    SourceLoc loc;
    std::optional<json::Value> override_value;  // from -D
    std::string override_text;
    bool used = false;
  };

  void read_params(const json::Value& root);
  void apply_defines(const json::Value& root);
  void read_camera(const json::Value& v);
  void read_render_defaults(const json::Value& v);
  void read_materials(const json::Value& v);
  std::optional<CheckerTexture> read_texture(const json::Value& material, const std::string& what);
  void read_lights(const json::Value& v);
  void read_shapes(const json::Value& v);  // scene_json_shapes.cpp
  void read_shape(const json::Value& v, const std::string& what);
  void read_sphere(const json::Value& v, const std::string& what);
  void read_plane(const json::Value& v, const std::string& what);
  void read_polygon(const json::Value& v, const std::string& what, const std::string& index);
  void read_cylinder_or_cone(const json::Value& v, const std::string& what, const std::string& type);
  void read_mesh(const json::Value& v, const std::string& what);
  void report_unused();

  const io::TextFile& file_;
  const SceneLoadOptions& options_;
  DiagnosticSink sink_;
  Scene scene_;
  std::map<std::string, Param> params_;
  std::map<std::string, uint32_t> materials_;
  std::vector<bool> material_used_;
  int default_material_ = -1;
};

// v / |v| (len = |v| > 0), or v itself when it is of unit length within 1e-12 already: a
// direction written back from a loaded scene (Scene.to_dict), normalised when it was first
// read, reloads bit for bit.
inline Vec3 unit_direction(const Vec3& v, double len) { return std::fabs(len - 1) <= 1e-12 ? v : v / len; }

// "$name" with an identifier name: the only strings that are substituted.
bool is_param_reference(const std::string& s);
bool is_identifier(const std::string& s);

}  // namespace ct::scene_json
