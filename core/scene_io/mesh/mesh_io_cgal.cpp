// The CGAL gateway for mesh files: the only file that includes CGAL. CGAL's OBJ, OFF and
// PLY readers (the ones CGAL::IO::read_polygon_soup dispatches to) run over the bytes we
// already read, so a file is read from disk once, the extension test stays ours (case-
// insensitive) and our scanner (mesh_scan.h) and CGAL see the same text.
#include "core/scene_io/mesh/mesh_io_cgal.h"

#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Simple_cartesian.h>

#include <iostream>
#include <sstream>
#include <streambuf>

#include "core/scene_io/mesh/mesh_scan.h"
#include "core/util/resource_limits.h"

namespace ct {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;

// A read-only istream over memory (std::ispanstream is C++23).
class MemoryBuf : public std::streambuf {
 public:
  MemoryBuf(const char* data, size_t size) {
    char* p = const_cast<char*>(data);  // never written: the streambuf is input only
    setg(p, p, p + size);
  }

 protected:
  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode) override {
    char* target = dir == std::ios_base::beg   ? eback() + off
                   : dir == std::ios_base::cur ? gptr() + off
                                               : egptr() + off;
    if (target < eback() || target > egptr()) return pos_type(off_type(-1));
    setg(eback(), target, egptr());
    return pos_type(target - eback());
  }
  pos_type seekpos(pos_type pos, std::ios_base::openmode which) override {
    return seekoff(off_type(pos), std::ios_base::beg, which);
  }
};

// CGAL's readers explain failures on std::cerr (with verbose set) and print notes on
// std::cout; keep what they say for our message instead of letting it reach the terminal.
class StreamCapture {
 public:
  explicit StreamCapture(std::ostream& s) : stream_(s), old_(s.rdbuf(text_.rdbuf())) {}
  ~StreamCapture() { stream_.rdbuf(old_); }
  std::string text() const { return text_.str(); }

 private:
  std::ostream& stream_;
  std::ostringstream text_;
  std::streambuf* old_;
};

// What reading a mesh of these counts and adding it to a scene takes at its peak: CGAL's
// points (and the slack of their vector) and faces (a vector each, with malloc's header),
// our copy of the points, then the scene's polygons, their locations and a vertex per corner.
uint64_t mesh_memory_estimate(const MeshScan& s) {
  const uint64_t cgal = s.vertices * 2 * sizeof(Kernel::Point_3) +
                        s.faces * (2 * sizeof(std::vector<std::size_t>) + 16) + s.corners * sizeof(std::size_t);
  const uint64_t ours = s.vertices * 2 * sizeof(Vec3) + s.faces * sizeof(int);
  const uint64_t scene = s.corners * sizeof(Vec3) + s.faces * (sizeof(Polygon) + sizeof(SourceLoc));
  return cgal + ours + scene;
}

// CGAL's reader for `ext` over the bytes in memory. On failure, `said` is what CGAL gave
// as the reason (an exception's text, what it wrote to std::cerr) on one line, cut short.
bool read_with_cgal(const io::TextFile& file, const std::string& ext, std::vector<Kernel::Point_3>& points,
                    std::vector<std::vector<std::size_t>>& faces, std::string& said) {
  bool ok = false;
  {
    MemoryBuf buf(file.data.data(), file.data.size());
    std::istream in(&buf);
    StreamCapture errors(std::cerr), notes(std::cout);
    const auto np = CGAL::parameters::verbose(true);
    try {
      if (ext == "obj") ok = CGAL::IO::read_OBJ(in, points, faces, np);
      else if (ext == "off")
        ok = CGAL::IO::read_OFF(in, points, faces, np);
      else
        ok = CGAL::IO::read_PLY(in, points, faces, np);
    } catch (const std::exception& e) {
      ok = false;
      said = e.what();
    }
    said += errors.text();
  }
  while (!said.empty() && (said.back() == '\n' || said.back() == ' ')) said.pop_back();
  for (char& c : said)
    if (c == '\n') c = ';';
  if (said.size() > 200) said = said.substr(0, 200) + "...";
  return ok;
}

}  // namespace

PolygonSoup read_polygon_soup(const io::TextFile& file, const std::string& ext, uint64_t max_bytes) {
  const SourceLoc where{file.path, 0, 0};
  MeshScan scan = scan_mesh_file(file, ext);
  if (scan.problem) throw SceneError({*scan.problem});
  const uint64_t needed = mesh_memory_estimate(scan);
  if (needed > max_bytes)
    io::fail(where, "the mesh (" + std::to_string(scan.vertices) + " vertices, " + std::to_string(scan.faces) +
                        " faces) " + over_memory_limit(needed, "reading it into the scene", max_bytes));

  std::vector<Kernel::Point_3> points;
  std::vector<std::vector<std::size_t>> faces;
  std::string said;
  if (!read_with_cgal(file, ext, points, faces, said))
    io::fail(where,
             "CGAL could not read the mesh" + (said.empty() ? std::string(" (it gave no reason)") : ": " + said));

  PolygonSoup soup;
  soup.points.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3 p{points[i].x(), points[i].y(), points[i].z()};
    if (!is_finite(p)) io::fail(where, "vertex " + std::to_string(i) + " has a non-finite coordinate");
    soup.points.push_back(p);
  }
  for (size_t f = 0; f < faces.size(); ++f) {
    if (faces[f].size() < 3)
      io::fail(where, "face " + std::to_string(f) + " has " + std::to_string(faces[f].size()) +
                          " vertices; a face needs at least 3");
    for (std::size_t idx : faces[f])
      if (idx >= points.size())
        io::fail(where, "face " + std::to_string(f) + " refers to vertex " + std::to_string(idx) +
                            ", but the mesh has " + std::to_string(points.size()) + " vertices");
  }
  soup.faces = std::move(faces);
  if (scan.face_lines.size() == soup.faces.size()) soup.face_lines = std::move(scan.face_lines);
  if (soup.faces.empty()) io::fail(where, "the mesh has no faces");
  return soup;
}

}  // namespace ct
