// Triangle and polygon meshes from OBJ, PLY (ASCII or binary) and OFF files. Reading is
// CGAL's (mesh_io_cgal.cpp is the only file that includes CGAL); our own scanner
// (mesh_scan.h) checks text files first, so errors name file:line:col and hostile counts
// never reach CGAL's allocations. mesh_scene.cpp turns the polygon soup into scene
// polygons (validation, planarity, splitting, transforms).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/scene.h"
#include "core/scene_io/scene_io_text.h"

namespace ct {

struct PolygonSoup {
  std::vector<Vec3> points;
  std::vector<std::vector<std::size_t>> faces;  // indices into points
  std::vector<int> face_lines;                  // line of each face in the file; empty for binary files
};

// Reads the file (already in memory) with CGAL. `ext` is "obj", "ply" or "off". Throws
// SceneError: file:line:col for text files that our scanner rejects, else the file and
// what CGAL said.
// Also throws when reading the mesh and adding it to a scene would take more than
// `max_bytes` (estimated from the scanner's counts before CGAL allocates anything).
PolygonSoup read_polygon_soup(const io::TextFile& file, const std::string& ext, uint64_t max_bytes);

// Applied to every vertex as scale, then rotate, then translate.
struct MeshTransform {
  Vec3 scale{1, 1, 1};
  Vec3 rotate_axis{0, 0, 1};  // need not be unit; non-zero
  double rotate_deg = 0;
  Vec3 translate{0, 0, 0};
  Vec3 apply(const Vec3& p) const;
};

// Reads the mesh at `path` and appends its faces to the scene: planar faces stay polygons
// and non-planar ones become triangles, zero-area ones are dropped (polygon_fate, the rule
// of every format); each kind is counted in one warning. Every face gets the
// mesh file's line of that face as its SourceLoc (text formats), else `loc`. A transform with an odd
// number of negative scale factors mirrors the mesh, so faces are reversed to keep their
// orientation.
// The file must fit `max_memory` (the run's --max-memory).
void append_mesh(Scene& scene, const std::string& path, const MeshTransform& transform, uint32_t material,
                 const SourceLoc& loc, uint64_t max_memory);

}  // namespace ct
