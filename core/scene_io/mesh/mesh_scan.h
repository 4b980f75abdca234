// Our own checker for mesh files, run before CGAL reads them. CGAL's readers say only
// "failed", so this finds the first line they (or our validation) would reject and names
// file:line:col and what was expected; and it rejects counts that would make CGAL allocate
// absurdly (an OFF header claiming 10^9 vertices) before CGAL sees them.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/scene_io/scene_io_text.h"

namespace ct {

struct MeshScan {
  std::optional<Diagnostic> problem;  // the first one, or nothing
  std::vector<int> face_lines;        // line of each face, in file order (text files only)
  // What the file holds, for the memory estimate before CGAL reads it (binary OFF: the
  // header's counts, corners estimated as 3 per face).
  uint64_t vertices = 0, faces = 0, corners = 0;
};

// Checks an OBJ, OFF or PLY (ASCII or binary) file: syntax, numbers (finite), face sizes
// (3..kMaxPolygonVertices) and vertex indices; and notes where each face is, for SourceLocs.
MeshScan scan_mesh_file(const io::TextFile& file, const std::string& ext);

}  // namespace ct
