// Mesh faces into scene polygons (planar faces kept, non-planar ones split, zero-area ones
// dropped; transforms applied), and scenes made of one mesh given directly. No CGAL here:
// reading is mesh_io_cgal.cpp's.
#include <cmath>
#include <numbers>

#include "core/scene_io/mesh/mesh_io_cgal.h"
#include "core/scene_io/polygon_util.h"
#include "core/scene_io/scene_loaders.h"

namespace ct {

Vec3 MeshTransform::apply(const Vec3& p) const {
  const Vec3 s{p.x * scale.x, p.y * scale.y, p.z * scale.z};
  Vec3 r = s;
  if (rotate_deg != 0) {
    // Rodrigues' formula about the unit axis k.
    const Vec3 k = normalize(rotate_axis);
    const double a = rotate_deg * std::numbers::pi / 180;
    const double c = std::cos(a), sn = std::sin(a);
    r = s * c + cross(k, s) * sn + k * (dot(k, s) * (1 - c));
  }
  return r + translate;
}

namespace {

// The mesh's points under the transform; a point it takes beyond double's range fails the
// load.
std::vector<Vec3> transformed_points(const PolygonSoup& soup, const MeshTransform& t, const io::TextFile& file) {
  std::vector<Vec3> pts(soup.points.size());
  for (size_t i = 0; i < pts.size(); ++i) pts[i] = t.apply(soup.points[i]);
  for (const Vec3& p : pts)
    if (!is_finite(p)) io::fail({file.path, 0, 0}, "the transform makes a vertex coordinate overflow");
  return pts;
}

// How many faces of a mesh each polygon rule met, and the first face of each rule that
// warns.
struct FaceCounts {
  size_t kept = 0;      // polygons added (a split face adds its triangles)
  size_t dropped = 0;   // degenerate faces
  size_t split = 0;     // non-planar faces
  size_t fallback = 0;  // split faces that needed a fan
  size_t first_dropped = 0, first_split = 0;
};

// The warnings for dropped and split faces; a mesh with no face left fails the load.
void report_faces(Scene& scene, const io::TextFile& file, const PolygonSoup& soup, const FaceCounts& n) {
  auto where = [&](size_t f) {
    return soup.face_lines.empty() ? *file.path + " (face " + std::to_string(f) + ", from 0)"
                                   : *file.path + ":" + std::to_string(soup.face_lines[f]);
  };
  if (n.dropped)
    scene.warnings.push_back(where(n.first_dropped) + ": dropped " + std::to_string(n.dropped) +
                             " degenerate (zero-area) face" + (n.dropped > 1 ? "s" : "") +
                             " of the mesh (this is the first)");
  if (n.split)
    scene.warnings.push_back(
        where(n.first_split) + ": split " + std::to_string(n.split) + " non-planar face" + (n.split > 1 ? "s" : "") +
        " of the mesh into triangles (this is the first" +
        (n.fallback ? "; " + std::to_string(n.fallback) + " needed a fan: self-intersecting or very large"
                    : std::string()) +
        ")");
  if (n.kept == 0 && soup.face_lines.empty())
    io::fail({file.path, 0, 0}, "every face of the mesh is degenerate (zero area)");
  if (n.kept == 0)
    io::fail({file.path, soup.face_lines[0], 0},
             "every face of the mesh is degenerate (zero area); this is the first",
             io::line_number_text(file.data, soup.face_lines[0], 0));
}

}  // namespace

void append_mesh(Scene& scene, const std::string& path, const MeshTransform& t, uint32_t material,
                 const SourceLoc& loc, uint64_t max_memory) {
  scene.mesh_files.push_back(path);
  const io::TextFile file = io::read_text_file(path, max_memory);
  const uint64_t used = scene.memory_bytes() + file.data.capacity();
  const PolygonSoup soup = read_polygon_soup(file, io::extension_lower(path),
                                             max_memory > used ? max_memory - used : 0);
  const std::vector<Vec3> pts = transformed_points(soup, t, file);
  const bool mirrored = ((t.scale.x < 0) != (t.scale.y < 0)) != (t.scale.z < 0);

  FaceCounts n;
  std::vector<Vec3> face;
  SourceLoc face_loc = loc;
  auto emit = [&](const Vec3* v, size_t count) {
    Polygon p;
    p.first = static_cast<uint32_t>(scene.vertices.size());
    p.count = static_cast<uint32_t>(count);
    p.material = material;
    for (size_t i = 0; i < count; ++i) scene.vertices.push_back(v[mirrored ? count - 1 - i : i]);
    if (!scene.normals.empty()) scene.normals.resize(scene.vertices.size());
    scene.polygons.push_back(p);
    scene.polygon_locs.push_back(face_loc);
    ++n.kept;
  };
  for (size_t f = 0; f < soup.faces.size(); ++f) {
    face.clear();
    for (size_t idx : soup.faces[f]) face.push_back(pts[idx]);
    if (!soup.face_lines.empty()) face_loc = {file.path, soup.face_lines[f], 0};
    const PolygonFate fate = polygon_fate(face.data(), face.size());
    if (fate == PolygonFate::drop_degenerate) {
      if (n.dropped++ == 0) n.first_dropped = f;
      continue;
    }
    if (fate == PolygonFate::keep) {
      emit(face.data(), face.size());
      continue;
    }
    if (n.split++ == 0) n.first_split = f;
    bool used_fan = false;
    const std::vector<uint32_t> tris = triangulate_mesh_face(face.data(), face.size(), used_fan);
    n.fallback += used_fan;
    for (size_t k = 0; k + 2 < tris.size(); k += 3) {
      const Vec3 tri[3] = {face[tris[k]], face[tris[k + 1]], face[tris[k + 2]]};
      if (!polygon_is_degenerate(tri, 3)) emit(tri, 3);
    }
  }
  report_faces(scene, file, soup, n);
}

Scene load_mesh_scene(const std::string& path, const SceneLoadOptions& options) {
  const SourceLoc where{std::make_shared<const std::string>(path), 0, 0};
  if (!options.defines.empty()) {
    const auto& [key, value] = *options.defines.begin();
    io::fail(where, "mesh files have no parameters: -D " + key + "=" + value +
                        " cannot apply (scene variables need a .json scene)");
  }
  Scene scene;
  scene.path = path;
  Material m;
  m.name = "<default>";
  m.loc = where;
  scene.materials.push_back(m);
  append_mesh(scene, path, MeshTransform{}, 0, where, options.max_memory);
  frame_default_view(scene);
  scene.camera.loc = where;
  scene.lights.back().loc = where;
  scene.finalize();
  return scene;
}

}  // namespace ct
