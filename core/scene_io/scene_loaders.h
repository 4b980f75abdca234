// The per-format loaders behind load_scene() (scene_load.cpp dispatches by extension).
// Internal to ct_scene_io: everything else calls load_scene().
#pragma once

#include <string>

#include "core/scene.h"
#include "core/scene_io/scene_io_text.h"

namespace ct {

Scene load_nff_scene(const io::TextFile& file, const SceneLoadOptions& options);
Scene load_json_scene(const io::TextFile& file, const SceneLoadOptions& options);
// A mesh given directly (.obj/.ply/.off): default camera, light and material.
Scene load_mesh_scene(const std::string& path, const SceneLoadOptions& options);

// Throws SceneError at `loc` when the scene's arrays (with room to grow) plus `more_bytes`
// (the file held in memory) exceed `limit` (--max-memory). The loaders call it as
// they grow the scene, so that a small file that asks for too much (a million cylinders of
// 4096 facets, a mesh added a hundred times) stops before it allocates.
void check_scene_memory(const Scene& scene, uint64_t more_bytes, uint64_t limit, const SourceLoc& loc);

// Camera and light for a scene that has none: see FORMAT.md, "Meshes given directly".
void frame_default_view(Scene& scene);

}  // namespace ct
