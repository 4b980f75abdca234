// JSON scene reader, part 2: the "shapes" array (sphere, plane, polygon, cylinder, cone,
// mesh). Each shape's problems are recorded and the next shape is read, so one run
// reports every bad shape (up to the sink's limit).
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/limits.h"
#include "core/scene_io/json/scene_json_reader.h"
#include "core/scene_io/mesh/mesh_io_cgal.h"
#include "core/scene_io/polygon_util.h"
#include "core/scene_io/scene_loaders.h"
#include "core/scene_io/tessellate.h"

namespace ct::scene_json {

using json::Kind;
using json::Value;

static const std::vector<std::string> kShapeTypes = {"sphere", "plane", "polygon", "cylinder", "cone", "mesh"};

// The "vertices" of a polygon: 3 to kMaxPolygonVertices points.
static std::vector<Vec3> polygon_vertices(Reader& r, const Value& key) {
  const Resolved res = r.resolve(key);
  const Value& vs = *res.value;
  if (!vs.is(Kind::array))
    r.fail(key.loc, "expected an array of [x, y, z] vertices for the polygon, got " + json::to_text(vs) + res.via);
  if (vs.items.size() < 3)
    r.fail(key.loc, "a polygon needs at least 3 vertices, got " + std::to_string(vs.items.size()));
  if (vs.items.size() > static_cast<size_t>(kMaxPolygonVertices))
    r.fail(key.loc, "the polygon's " + std::to_string(vs.items.size()) + " vertices are absurd (the limit is " +
                        std::to_string(kMaxPolygonVertices) + ")");
  std::vector<Vec3> pts;
  pts.reserve(vs.items.size());
  static const std::string kVertex = "polygon vertex";
  for (size_t k = 0; k < vs.items.size(); ++k) {
    const Value& item = vs.items[k];
    // The message names the vertex only when there is one to give (hot path).
    const bool plain = item.is(Kind::array) && item.items.size() == 3 && item.items[0].is(Kind::number) &&
                       item.items[1].is(Kind::number) && item.items[2].is(Kind::number);
    pts.push_back(plain ? r.vec3(item, kVertex) : r.vec3(item, "polygon vertices[" + std::to_string(k) + "]"));
  }
  return pts;
}

// The optional "normals" of a polygon: one non-zero shading normal per vertex (normalised),
// as NFF's "pp" gives them.
static std::vector<Vec3> polygon_normals(Reader& r, const Value& polygon, size_t vertex_count) {
  const Value* key = polygon.find("normals");
  if (!key) return {};
  const Resolved res = r.resolve(*key);
  const Value& ns = *res.value;
  if (!ns.is(Kind::array) || ns.items.size() != vertex_count)
    r.fail(key->loc, "expected an array of " + std::to_string(vertex_count) +
                         " [x, y, z] normals (one per vertex) for the polygon, got " +
                         (ns.is(Kind::array) ? "an array of " + std::to_string(ns.items.size()) : json::to_text(ns)) +
                         res.via);
  std::vector<Vec3> normals;
  normals.reserve(vertex_count);
  for (size_t k = 0; k < vertex_count; ++k) {
    const Vec3 n = r.vec3(ns.items[k], "polygon normals[" + std::to_string(k) + "]");
    const double len = length(n);
    if (!(len > 0) || !std::isfinite(len))
      r.fail_value(ns.items[k], "the polygon normal " + std::to_string(k) + " is zero (or overflows)");
    normals.push_back(unit_direction(n, len));
  }
  return normals;
}

// `normals`: none, or one per corner (the polygon then shades with them, as an NFF patch).
static void add_polygon(Scene& s, const Vec3* corners, size_t n, uint32_t material, const SourceLoc& loc,
                        const Vec3* normals = nullptr) {
  Polygon p;
  p.first = static_cast<uint32_t>(s.vertices.size());
  p.count = static_cast<uint32_t>(n);
  p.material = material;
  p.has_vertex_normals = normals != nullptr;
  if (normals && s.normals.empty()) s.normals.resize(s.vertices.size());  // parallel from the first on
  s.vertices.insert(s.vertices.end(), corners, corners + n);
  if (normals) s.normals.insert(s.normals.end(), normals, normals + n);
  else if (!s.normals.empty())
    s.normals.resize(s.vertices.size());
  s.polygons.push_back(p);
  s.polygon_locs.push_back(loc);
}

// The optional "transform": scale (a number or per axis), rotate (axis, deg), translate.
static MeshTransform mesh_transform(Reader& r, const Value& mesh) {
  MeshTransform t;
  const Value* tv = mesh.find("transform");
  if (!tv) return t;
  const std::string tw = "mesh transform";
  r.require_object(*tv, tw);
  r.check_keys(*tv, {"scale", "rotate", "translate"}, "the " + tw);
  if (const Value* sc = tv->find("scale")) {
    const Resolved res = r.resolve(*sc);
    if (res.value->is(Kind::number)) {
      const double k = res.value->number;
      t.scale = {k, k, k};
    } else {
      t.scale = r.vec3(*sc, tw + " scale");
    }
    if (t.scale.x == 0 || t.scale.y == 0 || t.scale.z == 0)
      r.fail_value(*sc, "the mesh transform scale has a zero factor: the mesh would be flat");
  }
  if (const Value* rv = tv->find("rotate")) {
    r.require_object(*rv, tw + " rotate");
    r.check_keys(*rv, {"axis", "deg"}, "the " + tw + " rotate");
    t.rotate_axis = r.vec3_key(*rv, "axis", tw + " rotate");
    if (!(length(t.rotate_axis) > 0)) r.fail_value(*rv->find("axis"), "the mesh rotation axis is zero");
    t.rotate_deg = r.number_key(*rv, "deg", tw + " rotate");
  }
  t.translate = r.vec3_key(*tv, "translate", tw, Vec3{0, 0, 0});
  return t;
}

void Reader::read_shapes(const Value& v) {
  if (!v.is(Kind::array)) fail(v.loc, "expected an array for shapes, got " + json::to_text(v));
  for (size_t i = 0; i < v.items.size(); ++i) {
    const std::string what = "shapes[" + std::to_string(i) + "]";
    try {
      read_shape(v.items[i], what);
    } catch (const FieldError& e) {
      sink_.error(e.diag.loc, e.diag.message, e.diag.source_line);
    }
    check_scene_memory(scene_, file_.data.capacity(), options_.max_memory, v.items[i].loc);
  }
}

void Reader::read_shape(const Value& v, const std::string& index) {
  require_object(v, index);
  const Value& type_v = require_key(v, "type", index);
  if (!type_v.is(Kind::string) ||
      std::find(kShapeTypes.begin(), kShapeTypes.end(), type_v.string) == kShapeTypes.end()) {
    const std::string guess = type_v.is(Kind::string) ? io::closest_name(type_v.string, kShapeTypes) : "";
    fail(type_v.loc, "unknown shape type " + json::to_text(type_v) + " in " + index +
                         (guess.empty() ? "" : "; did you mean '" + guess + "'?") +
                         "; valid types: " + io::join_names(kShapeTypes));
  }
  const std::string& type = type_v.string;
  const std::string what = type + " " + index;
  if (type == "sphere") read_sphere(v, what);
  else if (type == "plane")
    read_plane(v, what);
  else if (type == "polygon")
    read_polygon(v, what, index);
  else if (type == "cylinder" || type == "cone")
    read_cylinder_or_cone(v, what, type);
  else
    read_mesh(v, what);
}

void Reader::read_sphere(const Value& v, const std::string& what) {
  check_keys(v, {"type", "center", "radius", "material", "inside_visible"}, what);
  Sphere sp;
  sp.center = point_key(v, "center", "sphere");
  sp.radius = size_key(v, "radius", "sphere");
  if (!(sp.radius > 0))
    fail_value(*v.find("radius"), "the sphere radius must be > 0, got " +
                                      json::to_text(*resolve(*v.find("radius")).value) +
                                      " (for the inside only, set \"inside_visible\": true)");
  sp.inside_visible = boolean_key(v, "inside_visible", "sphere", false);
  sp.material = material_key(v, what);
  if (const Material& m = scene_.materials[sp.material]; m.checker)
    fail_value(*v.find("material"), "the material '" + m.name + "' of " + what +
                                        " has a checker texture: checker needs a plane or polygon (its squares lie "
                                        "in the surface's plane)");
  scene_.spheres.push_back(sp);
  scene_.sphere_locs.push_back(v.loc);
}

void Reader::read_plane(const Value& v, const std::string& what) {
  check_keys(v, {"type", "point", "normal", "material"}, what);
  Plane p;
  p.point = point_key(v, "point", "plane");
  const Vec3 n = vec3_key(v, "normal", "plane");
  const double len = length(n);
  if (!(len > 0) || !std::isfinite(len))
    fail_value(*v.find("normal"), "the plane normal is zero (or overflows): it has no direction");
  p.normal = unit_direction(n, len);
  p.material = material_key(v, what);
  scene_.planes.push_back(p);
  scene_.plane_locs.push_back(v.loc);
}

// Kept whole when planar, split into triangles (with a warning) when not, dropped (with a
// warning) when of zero area: the rule of every format (core/scene_io/polygon_util.h).
void Reader::read_polygon(const Value& v, const std::string& what, const std::string& index) {
  check_keys(v, {"type", "vertices", "normals", "material"}, what);
  const std::vector<Vec3> pts = polygon_vertices(*this, require_key(v, "vertices", what));
  const std::vector<Vec3> normals = polygon_normals(*this, v, pts.size());
  const uint32_t material = material_key(v, what);
  if (polygon_is_degenerate(pts.data(), pts.size())) {
    scene_.warnings.push_back(v.loc.str() + ": dropped a degenerate polygon (" + index + ", zero area)");
    return;
  }
  if (polygon_fate(pts.data(), pts.size()) != PolygonFate::split_nonplanar) {
    add_polygon(scene_, pts.data(), pts.size(), material, v.loc, normals.empty() ? nullptr : normals.data());
    return;
  }
  scene_.warnings.push_back(v.loc.str() + ": split a non-planar polygon (" + index + ", a vertex " +
                            std::to_string(polygon_relative_nonplanarity(pts.data(), pts.size())) +
                            " of its size off its mean plane; the tolerance is 1e-6) into triangles");
  bool used_fan = false;
  const std::vector<uint32_t> tris = triangulate_mesh_face(pts.data(), pts.size(), used_fan);
  for (size_t k = 0; k + 2 < tris.size(); k += 3) {
    const Vec3 tri[3] = {pts[tris[k]], pts[tris[k + 1]], pts[tris[k + 2]]};
    if (polygon_is_degenerate(tri, 3)) continue;
    if (normals.empty()) {
      add_polygon(scene_, tri, 3, material, v.loc);
    } else {
      const Vec3 tri_normals[3] = {normals[tris[k]], normals[tris[k + 1]], normals[tris[k + 2]]};
      add_polygon(scene_, tri, 3, material, v.loc, tri_normals);
    }
  }
}

// Both become tessellated surfaces (core/scene_io/tessellate.h); a cylinder is a cone of equal radii.
void Reader::read_cylinder_or_cone(const Value& v, const std::string& what, const std::string& type) {
  ConeSpec c;
  if (type == "cylinder") {
    check_keys(v, {"type", "base", "apex", "radius", "segments", "inside_visible", "material"}, what);
    c.base = vec3_key(v, "base", type);
    c.apex = vec3_key(v, "apex", type);
    c.base_radius = c.apex_radius = number_key(v, "radius", type);
    if (!(c.base_radius > 0)) fail_value(*v.find("radius"), "the cylinder radius must be > 0");
  } else {
    check_keys(v, {"type", "base", "base_radius", "apex", "apex_radius", "segments", "inside_visible", "material"},
               what);
    c.base = vec3_key(v, "base", type);
    c.base_radius = number_key(v, "base_radius", type);
    c.apex = vec3_key(v, "apex", type);
    c.apex_radius = number_key(v, "apex_radius", type);
    if (c.base_radius < 0 || c.apex_radius < 0) fail_value(v, "the cone radii must be >= 0");
    if (c.base_radius == 0 && c.apex_radius == 0) fail_value(v, "the cone radii are both zero");
  }
  // Only the inside seen: NFF's negative radii.
  if (boolean_key(v, "inside_visible", type, false)) {
    c.base_radius = -c.base_radius;
    c.apex_radius = -c.apex_radius;
  }
  int segments = options_.cylinder_segments;
  if (const Value* sv = v.find("segments")) {
    const double n = number_key(v, "segments", type);
    if (!(n == std::floor(n) && n >= kMinCylinderSegments && n <= kMaxCylinderSegments))
      fail_value(*sv, "the " + type + " segments must be an integer " + std::to_string(kMinCylinderSegments) + ".." +
                          std::to_string(kMaxCylinderSegments));
    segments = static_cast<int>(n);
  }
  const std::string problem = cone_problem(c);
  if (!problem.empty()) fail_value(v, "the " + type + ": " + problem);
  append_tessellated_cone(scene_, c, segments, material_key(v, what), v.loc);
}

void Reader::read_mesh(const Value& v, const std::string& what) {
  check_keys(v, {"type", "file", "material", "transform"}, what);
  const std::string rel = string_key(v, "file", "mesh");
  const Value& file_v = *v.find("file");
  const std::string ext = io::extension_lower(rel);
  if (ext != "obj" && ext != "ply" && ext != "off")
    fail(file_v.loc, "the mesh file " + io::quote(rel) + " must end in .obj, .ply or .off (any case)");
  namespace fs = std::filesystem;
  const fs::path p(rel);
  const std::string path = p.is_absolute() ? rel
                                           : (fs::path(*file_.path).parent_path() / p).lexically_normal().string();
  const MeshTransform t = mesh_transform(*this, v);
  const uint32_t material = material_key(v, what);
  try {
    append_mesh(scene_, path, t, material, v.loc, options_.max_memory);
  } catch (const SceneError& e) {
    // The mesh file's own diagnostics, each pointing back at the scene entry.
    for (const Diagnostic& d : e.diagnostics())
      sink_.error(d.loc, d.message + " (the mesh of " + what + " at " + v.loc.str() + ")", d.source_line);
  }
}

}  // namespace ct::scene_json
