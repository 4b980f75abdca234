// load_scene(): picks the reader by the file's extension (case-insensitive) and checks the
// options every reader relies on. Also the default view for scenes without a camera.
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>

#include "core/limits.h"
#include "core/scene_io/scene_loaders.h"
#include "core/scene_io/scene_ranges.h"

namespace ct {

namespace {

// The checks every reader relies on, for a scene named `name` (a file, or a text's name).
std::string checked_extension(const std::string& name, const SceneLoadOptions& options, bool text) {
  const std::string ext = io::extension_lower(name);
  const SourceLoc where{std::make_shared<const std::string>(name), 0, 0};
  if (text && ext != "json" && ext != "nff")
    io::fail(where, "a scene given as text must be named .json or .nff, got '" + name + "'");
  if (ext != "json" && ext != "nff" && ext != "obj" && ext != "ply" && ext != "off")
    io::fail(where, (ext.empty() ? std::string("the file name has no extension")
                                 : "unknown scene file extension '." + ext + "'") +
                        "; expected one of .json, .nff, .obj, .ply, .off (any case)");
  if (options.cylinder_segments < kMinCylinderSegments || options.cylinder_segments > kMaxCylinderSegments)
    io::fail(where, "cylinder_segments must be " + std::to_string(kMinCylinderSegments) + ".." +
                        std::to_string(kMaxCylinderSegments) + ", got " + std::to_string(options.cylinder_segments));
  return ext;
}

// One range check for every format (error path only: the lines shown with the errors come
// from the scene's text, or, for mesh files, from reading them again).
void check_ranges(const Scene& scene, const io::TextFile& file, const SceneLoadOptions& options) {
  std::map<std::string, std::string> reread;
  check_scene_ranges(scene, [&](const SourceLoc& loc) -> SourceLine {
    if (!loc.file) return {};
    if (file.path && *loc.file == *file.path) return io::line_number_text(file.data, loc.line, loc.col);
    auto it = reread.find(*loc.file);
    if (it == reread.end()) {
      std::string text;
      std::error_code ec;
      if (std::filesystem::is_regular_file(*loc.file, ec)) {
        try {
          text = io::read_text_file(*loc.file, options.max_memory).data;
        } catch (const SceneError&) {
        }
      }
      it = reread.emplace(*loc.file, std::move(text)).first;
    }
    return io::line_number_text(it->second, loc.line, loc.col);
  });
}

}  // namespace

Scene load_scene(const std::string& path, const SceneLoadOptions& options) {
  const std::string ext = checked_extension(path, options, false);
  io::TextFile file;
  Scene scene;
  if (ext == "obj" || ext == "ply" || ext == "off") {
    scene = load_mesh_scene(path, options);
  } else {
    file = io::read_text_file(path, options.max_memory);
    scene = ext == "nff" ? load_nff_scene(file, options) : load_json_scene(file, options);
  }
  check_ranges(scene, file, options);
  return scene;
}

Scene load_scene_text(const std::string& text, const std::string& name, const SceneLoadOptions& options) {
  const std::string ext = checked_extension(name, options, true);
  if (text.size() > options.max_memory)
    io::fail(SourceLoc{std::make_shared<const std::string>(name), 0, 0},
             "the scene's text (" + format_bytes(text.size()) + ") exceeds the memory limit (" +
                 format_bytes(options.max_memory) + ")");
  io::TextFile file{std::make_shared<const std::string>(name), text};
  Scene scene = ext == "nff" ? load_nff_scene(file, options) : load_json_scene(file, options);
  check_ranges(scene, file, options);
  return scene;
}

void check_scene_memory(const Scene& scene, uint64_t more_bytes, uint64_t limit, const SourceLoc& loc) {
  // Twice what the arrays hold: room for their next growth, as a vector doubles.
  const uint64_t needed = 2 * scene.memory_bytes() + more_bytes;
  if (needed <= limit) return;
  io::fail(loc, "the scene " +
                    over_memory_limit(needed,
                                      "its " + std::to_string(scene.spheres.size()) + " spheres and " +
                                          std::to_string(scene.polygons.size()) + " polygons so far and the file",
                                      limit));
}

// Looks at the bounding box from the direction (1, -2, 1) (right, front and above in a
// z-up world: a three-quarter view that shows three faces of a box), z up, 45 degrees,
// from far enough that the bounding sphere fits the view; one light at the eye, so that
// everything visible is lit.
void frame_default_view(Scene& scene) {
  const Box3 b = scene.finite_bounds();
  Vec3 center{0, 0, 0};
  double radius = 1;
  if (!b.empty()) {
    center = b.center();
    radius = std::fmax(0.5 * length(b.extent()), 1e-6 * std::fmax(1.0, length(center)));
  }
  CameraSpec& c = scene.camera;
  c.fov_deg = 45;
  c.fov_convention = FovConvention::image_edges;
  c.up = {0, 0, 1};
  c.at = center;
  const double distance = 1.1 * radius / std::sin(c.fov_deg * std::numbers::pi / 360);
  c.from = center + normalize(Vec3{1, -2, 1}) * distance;
  c.width = c.height = 512;
  c.hither = 0;
  Light l;
  l.position = c.from;
  scene.lights.push_back(l);
}

}  // namespace ct
