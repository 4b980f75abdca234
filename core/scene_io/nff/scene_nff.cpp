// NFF reader (Eric Haines' Neutral File Format, spec in shared/spd/NFF.TXT): entities
// v b l f c s p pp and '#' comments, read token by token (nff_tokenizer.h). Errors name
// file:line:col; after an error the reader resumes at the next line that starts with an
// entity name, so one run reports several problems.
#include <algorithm>
#include <cmath>
#include <string>

#include "core/limits.h"
#include "core/scene_io/nff_tokenizer.h"
#include "core/scene_io/polygon_util.h"
#include "core/scene_io/scene_loaders.h"
#include "core/scene_io/scene_ranges.h"
#include "core/scene_io/tessellate.h"

namespace ct {
namespace {

using nff::Token;

constexpr int kDegenerateWarningsShown = 10;

const char* const kEntityList = "v, b, l, f, c, s, p, pp (and # for a comment)";

// One entity being read: its name for messages and the line it started on.
struct Entity {
  const char* noun;  // "sphere (s)"
  int line;
};

// A field of an entity, described lazily: the message is only built on an error.
struct Field {
  const char* name;  // "sphere radius", or "x" with a vertex index
  long long vertex = -1, count = 0;
  std::string str() const {
    if (vertex < 0) return name;
    return std::string(name) + " of vertex " + std::to_string(vertex + 1) + " of " + std::to_string(count);
  }
};

// Thrown inside one entity, caught by the entity loop, which records it and resyncs.
struct EntityError {
  Diagnostic diag;
};

class NffReader {
 public:
  NffReader(const io::TextFile& file, const SceneLoadOptions& options)
      : file_(file), options_(options), tok_(file.data) {}

  Scene read();

 private:
  SourceLoc loc(const Token& t) const { return {file_.path, t.line, t.col}; }
  SourceLoc loc_end() const { return {file_.path, tok_.end_line(), tok_.end_col()}; }
  [[noreturn]] void error_at(const Token& t, std::string msg) const {
    throw EntityError{{loc(t), std::move(msg), io::line_at(file_.data, t.offset)}};
  }
  [[noreturn]] void truncated(const Entity& e, const Field& f) const {
    throw EntityError{{loc_end(),
                       "the file ends inside the " + std::string(e.noun) + " started at line " +
                           std::to_string(e.line) + ": expected the " + f.str(),
                       io::line_at(file_.data, tok_.end_offset())}};
  }
  // "sphere (s): ", or "polygon (p) started at line 12: " when the error is on a later line.
  static std::string prefix(const Entity& e, const Token& at) {
    return std::string(e.noun) + (at.line == e.line ? std::string() : " started at line " + std::to_string(e.line)) +
           ": ";
  }

  double number(const Entity& e, const Field& f);
  Vec3 vec3(const Entity& e, const char* x, const char* y, const char* z);
  long long integer(const Entity& e, const Field& f);
  void keyword(const Entity& e, const char* word, const char* meaning);

  void read_view(const Token& start);
  void read_background(const Token& start);
  void read_light(const Token& start);
  void read_material(const Token& start);
  void read_cone(const Token& start);
  void read_sphere(const Token& start);
  void read_polygon(const Token& start, bool patch);
  // Its n vertices (with normals for a patch) onto the scene's arrays; none on an error.
  void read_polygon_vertices(const Entity& e, long long n, bool patch);
  // The polygon just read (its vertices from `first` on) as triangles, with a warning.
  void split_polygon(const Token& start, const Entity& e, size_t first, bool patch);

  // Objects need the view and lights first (the spec's order) and a material.
  void begin_object(const Token& start);
  void resync(bool after_unknown);
  // After the last entity: the summary warnings, the lights' SPD scaling, finalize().
  Scene finish();

  const io::TextFile& file_;
  const SceneLoadOptions& options_;
  nff::Tokenizer tok_;
  DiagnosticSink sink_;
  Scene scene_;
  int view_line_ = 0;          // 0 = no view yet
  int first_object_line_ = 0;  // 0 = no object yet
  int current_material_ = -1;  // -1 = no f yet
  bool has_patch_normals_ = false;
  int degenerate_dropped_ = 0;
  int nonplanar_split_ = 0;
};

double NffReader::number(const Entity& e, const Field& f) {
  Token t;
  if (!tok_.peek(t)) truncated(e, f);
  double v = 0;
  const io::NumberStatus s = io::parse_double(t.text, v);
  if (s != io::NumberStatus::ok)
    error_at(t, prefix(e, t) + "expected a number for the " + f.str() + ", " + io::describe_bad_number(t.text, s));
  tok_.skip();
  return v;
}

Vec3 NffReader::vec3(const Entity& e, const char* x, const char* y, const char* z) {
  const double a = number(e, {x});
  const double b = number(e, {y});
  return {a, b, number(e, {z})};
}

long long NffReader::integer(const Entity& e, const Field& f) {
  Token t;
  if (!tok_.peek(t)) truncated(e, f);
  long long v = 0;
  const io::NumberStatus s = io::parse_int64(t.text, v);
  if (s != io::NumberStatus::ok)
    error_at(t, prefix(e, t) + "expected an integer for the " + f.str() + ", " + io::describe_bad_number(t.text, s));
  tok_.skip();
  return v;
}

void NffReader::keyword(const Entity& e, const char* word, const char* meaning) {
  Token t;
  const std::string what = "'" + std::string(word) + "' keyword (" + meaning + ")";
  if (!tok_.peek(t)) truncated(e, {what.c_str()});
  if (t.text != word)
    error_at(t, prefix(e, t) + "expected the " + what + ", got " + io::quote(t.text) +
                    "; a view lists from, at, up, angle, hither, resolution in that order");
  tok_.skip();
}

void NffReader::read_view(const Token& start) {
  const Entity e{"view (v)", start.line};
  if (view_line_) error_at(start, "a second view (v); the first is at line " + std::to_string(view_line_));
  if (first_object_line_)
    error_at(start, "the view (v) must come before any object (the first object is at line " +
                        std::to_string(first_object_line_) + ")");
  // Counted as seen even if it turns out broken: its own error is enough, the objects
  // after it should not each report a missing view.
  view_line_ = start.line;
  CameraSpec& c = scene_.camera;
  keyword(e, "from", "eye position");
  c.from = vec3(e, "from x", "from y", "from z");
  keyword(e, "at", "look-at point");
  c.at = vec3(e, "at x", "at y", "at z");
  keyword(e, "up", "up vector");
  c.up = vec3(e, "up x", "up y", "up z");
  keyword(e, "angle", "field of view in degrees");
  Token angle_tok;
  tok_.peek(angle_tok);
  c.fov_deg = number(e, {"view angle"});
  keyword(e, "hither", "hither distance");
  Token hither_tok;
  tok_.peek(hither_tok);
  c.hither = number(e, {"hither distance"});
  keyword(e, "resolution", "image size in pixels");
  Token w_tok, h_tok;
  tok_.peek(w_tok);
  const long long w = integer(e, {"resolution width"});
  tok_.peek(h_tok);
  const long long h = integer(e, {"resolution height"});
  if (!(c.fov_deg > 0 && c.fov_deg < 180))
    error_at(angle_tok,
             prefix(e, angle_tok) + "the view angle must be in (0, 180) degrees, got " + io::quote(angle_tok.text));
  if (c.hither < 0)
    error_at(hither_tok,
             prefix(e, hither_tok) + "the hither distance must be >= 0, got " + io::quote(hither_tok.text));
  const std::string sides = "1.." + std::to_string(kMaxImageSide) + ", got ";
  if (w < 1 || w > kMaxImageSide)
    error_at(w_tok, prefix(e, w_tok) + "the resolution width must be " + sides + io::quote(w_tok.text));
  if (h < 1 || h > kMaxImageSide)
    error_at(h_tok, prefix(e, h_tok) + "the resolution height must be " + sides + io::quote(h_tok.text));
  // Out-of-range values would overflow these tests and be misreported as parallel; the
  // range check after loading names them (core/scene_io/scene_ranges.h).
  const Vec3 dir = c.at - c.from;
  const bool in_range = within_coordinate_range(c.from) && within_coordinate_range(c.at) &&
                        within_coordinate_range(c.up);
  if (in_range && !(length(dir) > 0))
    error_at(start, prefix(e, start) + "'from' and 'at' coincide: no view direction");
  if (in_range && !(length(cross(dir, c.up)) > 1e-12 * length(dir) * length(c.up)))
    error_at(start, prefix(e, start) + "the up vector is zero or parallel to the view direction");
  c.width = static_cast<int>(w);
  c.height = static_cast<int>(h);
  c.resolution_loc = loc(w_tok);
  c.fov_convention = FovConvention::pixel_centers;  // the spec: angle spans pixel centres
  c.loc = loc(start);
}

void NffReader::read_background(const Token& start) {
  const Entity e{"background (b)", start.line};
  scene_.background = vec3(e, "background red", "background green", "background blue");
  scene_.background_loc = loc(start);
}

void NffReader::read_light(const Token& start) {
  const Entity e{"light (l)", start.line};
  if (first_object_line_)
    error_at(start, "the light (l) must come before any object (the first object is at line " +
                        std::to_string(first_object_line_) + "), as the NFF spec requires");
  Light l;
  l.position = vec3(e, "light x", "light y", "light z");
  // The colour is optional: it is there when the next token is a number (a bad number
  // such as "nan" counts, so that it is reported rather than read as an entity name).
  Token t;
  double unused = 0;
  if (tok_.peek(t) && io::parse_double(t.text, unused) != io::NumberStatus::not_a_number)
    l.color = vec3(e, "light red", "light green", "light blue");
  l.loc = loc(start);
  scene_.lights.push_back(l);
}

void NffReader::read_material(const Token& start) {
  const Entity e{"material (f)", start.line};
  Material m;
  m.color = vec3(e, "material red", "material green", "material blue");
  m.kd = number(e, {"diffuse coefficient Kd"});
  m.ks = number(e, {"specular coefficient Ks"});
  // As the SPD's own tracers weigh the reflected ray; a fraction of the light (a Ks above 1
  // brightens the highlight, but would make the reflections between two mirrors grow).
  m.reflect = std::min(m.ks, 1.0);
  m.shine = number(e, {"Phong exponent Shine"});
  m.transmittance = number(e, {"transmittance T"});
  m.ior = number(e, {"index of refraction"});
  // The SPD writes 0 for the index of opaque materials; no bending where it is not positive.
  if (!(m.ior > 0)) m.ior = 1;
  m.loc = loc(start);
  // Consecutive identical f lines (rings.nff has 841) share one material.
  if (current_material_ >= 0) {
    const Material& p = scene_.materials[static_cast<size_t>(current_material_)];
    if (p.color.x == m.color.x && p.color.y == m.color.y && p.color.z == m.color.z && p.kd == m.kd && p.ks == m.ks &&
        p.shine == m.shine && p.transmittance == m.transmittance && p.ior == m.ior)
      return;
  }
  m.name = "f at line " + std::to_string(start.line);
  current_material_ = static_cast<int>(scene_.materials.size());
  scene_.materials.push_back(std::move(m));
}

void NffReader::begin_object(const Token& start) {
  if (!view_line_) error_at(start, "an object before the view (v); the NFF spec requires the view first");
  if (!first_object_line_) first_object_line_ = start.line;
  if (current_material_ < 0) {
    Material m;  // objects before any f: white, Kd = 1
    m.name = "default";
    m.loc = {file_.path, 0, 0};
    current_material_ = static_cast<int>(scene_.materials.size());
    scene_.materials.push_back(std::move(m));
  }
}

void NffReader::read_sphere(const Token& start) {
  const Entity e{"sphere (s)", start.line};
  begin_object(start);
  Sphere s;
  s.center = vec3(e, "sphere center x", "sphere center y", "sphere center z");
  Token r_tok;
  tok_.peek(r_tok);
  const double r = number(e, {"sphere radius"});
  if (r == 0) error_at(r_tok, prefix(e, r_tok) + "the sphere radius is zero");
  s.radius = std::fabs(r);
  s.inside_visible = r < 0;  // the spec: a negative radius shows only the inside
  s.material = static_cast<uint32_t>(current_material_);
  scene_.spheres.push_back(s);
  scene_.sphere_locs.push_back(loc(start));
}

void NffReader::read_cone(const Token& start) {
  const Entity e{"cylinder/cone (c)", start.line};
  begin_object(start);
  ConeSpec c;
  c.base = vec3(e, "base x", "base y", "base z");
  c.base_radius = number(e, {"base radius"});
  c.apex = vec3(e, "apex x", "apex y", "apex z");
  c.apex_radius = number(e, {"apex radius"});
  const std::string problem = cone_problem(c);
  if (!problem.empty()) error_at(start, prefix(e, start) + problem);
  append_tessellated_cone(scene_, c, options_.cylinder_segments, static_cast<uint32_t>(current_material_),
                          loc(start));
}

void NffReader::read_polygon(const Token& start, bool patch) {
  const Entity e{patch ? "polygonal patch (pp)" : "polygon (p)", start.line};
  begin_object(start);
  Token count_tok;
  tok_.peek(count_tok);
  const long long n = integer(e, {"vertex count"});
  if (n < 3)
    error_at(count_tok,
             prefix(e, count_tok) + "a polygon needs at least 3 vertices, got " + io::quote(count_tok.text));
  if (n > kMaxPolygonVertices)
    error_at(count_tok, prefix(e, count_tok) + "the vertex count " + io::quote(count_tok.text) +
                            " is absurd (the limit is " + std::to_string(kMaxPolygonVertices) + ")");
  if (patch && !has_patch_normals_) {
    // Scene::normals runs parallel to the vertices from the first patch on.
    has_patch_normals_ = true;
    scene_.normals.resize(scene_.vertices.size());
  }
  const size_t first = scene_.vertices.size();
  read_polygon_vertices(e, n, patch);
  const PolygonFate fate = polygon_fate(scene_.vertices.data() + first, static_cast<size_t>(n));
  if (fate == PolygonFate::split_nonplanar) {
    split_polygon(start, e, first, patch);
    return;
  }
  if (fate == PolygonFate::drop_degenerate) {
    if (degenerate_dropped_++ < kDegenerateWarningsShown)
      scene_.warnings.push_back(loc(start).str() + ": dropped a degenerate " + e.noun + " (zero area)");
    scene_.vertices.resize(first);
    if (has_patch_normals_) scene_.normals.resize(first);
    return;
  }
  Polygon p;
  p.first = static_cast<uint32_t>(first);
  p.count = static_cast<uint32_t>(n);
  p.material = static_cast<uint32_t>(current_material_);
  p.has_vertex_normals = patch;
  scene_.polygons.push_back(p);
  scene_.polygon_locs.push_back(loc(start));
}

void NffReader::read_polygon_vertices(const Entity& e, long long n, bool patch) {
  const size_t first = scene_.vertices.size();
  try {
    for (long long i = 0; i < n; ++i) {
      Vec3 v;
      v.x = number(e, {"x", i, n});
      v.y = number(e, {"y", i, n});
      v.z = number(e, {"z", i, n});
      scene_.vertices.push_back(v);
      if (patch) {
        Token nt;
        tok_.peek(nt);
        Vec3 nv;
        nv.x = number(e, {"normal x", i, n});
        nv.y = number(e, {"normal y", i, n});
        nv.z = number(e, {"normal z", i, n});
        const double len = length(nv);
        if (!(len > 0) || !std::isfinite(len))
          error_at(nt, prefix(e, nt) + "the normal of vertex " + std::to_string(i + 1) + " is zero or overflows");
        scene_.normals.push_back(nv / len);
      } else if (has_patch_normals_) {
        scene_.normals.push_back(Vec3{});
      }
    }
  } catch (...) {
    scene_.vertices.resize(first);
    if (has_patch_normals_) scene_.normals.resize(first);
    throw;
  }
}

void NffReader::split_polygon(const Token& start, const Entity& e, size_t first, bool patch) {
  const std::vector<Vec3> pts(scene_.vertices.begin() + static_cast<std::ptrdiff_t>(first), scene_.vertices.end());
  std::vector<Vec3> normals;
  if (has_patch_normals_)
    normals.assign(scene_.normals.begin() + static_cast<std::ptrdiff_t>(first), scene_.normals.end());
  if (nonplanar_split_++ < kDegenerateWarningsShown)
    scene_.warnings.push_back(loc(start).str() + ": split a non-planar " + e.noun + " (a vertex " +
                              std::to_string(polygon_relative_nonplanarity(pts.data(), pts.size())) +
                              " of its size off its mean plane; the tolerance is 1e-6) into triangles");
  scene_.vertices.resize(first);
  if (has_patch_normals_) scene_.normals.resize(first);
  bool used_fan = false;
  const std::vector<uint32_t> tris = triangulate_mesh_face(pts.data(), pts.size(), used_fan);
  for (size_t k = 0; k + 2 < tris.size(); k += 3) {
    const Vec3 tri[3] = {pts[tris[k]], pts[tris[k + 1]], pts[tris[k + 2]]};
    if (polygon_is_degenerate(tri, 3)) continue;
    Polygon p;
    p.first = static_cast<uint32_t>(scene_.vertices.size());
    p.count = 3;
    p.material = static_cast<uint32_t>(current_material_);
    p.has_vertex_normals = patch;
    for (int c = 0; c < 3; ++c) {
      scene_.vertices.push_back(tri[c]);
      if (has_patch_normals_) scene_.normals.push_back(normals[tris[k + static_cast<size_t>(c)]]);
    }
    scene_.polygons.push_back(p);
    scene_.polygon_locs.push_back(loc(start));
  }
}

static bool is_entity_name(std::string_view w) {
  return w == "v" || w == "b" || w == "l" || w == "f" || w == "c" || w == "s" || w == "p" || w == "pp";
}

// Skips to where reading can resume: the next line that starts with an entity name, or,
// after an error inside a known entity, with any word (so that a misspelt entity after
// it is still reported; after an unknown one, what follows is likely garbage too).
void NffReader::resync(bool after_unknown) {
  Token t;
  double unused = 0;
  while (tok_.peek(t)) {
    if (t.first_on_line && (is_entity_name(t.text) ||
                            (!after_unknown && io::parse_double(t.text, unused) == io::NumberStatus::not_a_number)))
      return;
    tok_.skip();
  }
}

Scene NffReader::read() {
  scene_.path = *file_.path;
  Token t;
  bool any_entity = false;
  while (tok_.next(t)) {
    any_entity = true;
    bool unknown = false;
    try {
      const std::string_view w = t.text;
      if (w == "s") read_sphere(t);
      else if (w == "p")
        read_polygon(t, false);
      else if (w == "pp")
        read_polygon(t, true);
      else if (w == "c")
        read_cone(t);
      else if (w == "f")
        read_material(t);
      else if (w == "l")
        read_light(t);
      else if (w == "v")
        read_view(t);
      else if (w == "b")
        read_background(t);
      else {
        unknown = true;
        error_at(t, "unknown NFF entity " + io::quote(w) + "; expected one of " + kEntityList);
      }
    } catch (const EntityError& err) {
      sink_.error(err.diag.loc, err.diag.message, err.diag.source_line);
      resync(unknown);
    }
    check_scene_memory(scene_, file_.data.capacity(), options_.max_memory, loc(t));
  }
  // What the whole file lacks is reported where it ends. A missing view is reached only
  // when the file has no object either (each object reports the missing view itself).
  if (!any_entity || (!view_line_ && !sink_.any())) {
    const SourceLoc end = io::end_of_file(file_);
    const std::string problem = any_entity
                                    ? "at end of file: no view (v) in the file; NFF requires one before the objects"
                                : file_.data.empty()
                                    ? "the file is empty: expected NFF entities"
                                    : "at end of file: the file has only comments: expected NFF entities";
    sink_.error(end, problem, io::line_number_text(file_.data, end.line, end.col));
  }
  sink_.throw_if_any();
  return finish();
}

Scene NffReader::finish() {
  if (degenerate_dropped_ > kDegenerateWarningsShown)
    scene_.warnings.push_back(*file_.path + ": dropped " + std::to_string(degenerate_dropped_) +
                              " degenerate polygons in all (the first " + std::to_string(kDegenerateWarningsShown) +
                              " are listed above)");
  if (nonplanar_split_ > kDegenerateWarningsShown)
    scene_.warnings.push_back(*file_.path + ": split " + std::to_string(nonplanar_split_) +
                              " non-planar polygons into triangles in all (the first " +
                              std::to_string(kDegenerateWarningsShown) + " are listed above)");
  if (scene_.lights.empty()) scene_.warnings.push_back(*file_.path + ": the scene has no lights (l)");
  // The spec leaves light intensity open; the SPD programs' convention is 1/sqrt(n) each.
  const double k = scene_.lights.empty() ? 1 : 1 / std::sqrt(double(scene_.lights.size()));
  for (Light& l : scene_.lights) l.color = l.color * k;
  if (has_patch_normals_) scene_.normals.resize(scene_.vertices.size());
  if (scene_.prim_count() == 0) scene_.warnings.push_back(*file_.path + ": the scene has no objects");
  scene_.finalize();
  return std::move(scene_);
}

}  // namespace

Scene load_nff_scene(const io::TextFile& file, const SceneLoadOptions& options) {
  if (!options.defines.empty()) {
    const auto& [key, value] = *options.defines.begin();
    io::fail({file.path, 0, 0}, "NFF scenes have no parameters: -D " + key + "=" + value +
                                    " cannot apply (scene variables need a .json scene)");
  }
  return NffReader(file, options).read();
}

}  // namespace ct
