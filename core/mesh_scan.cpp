// Mesh file checker (OBJ, OFF, PLY): see mesh_scan.h. Each scanner stops at the first
// problem; none allocates in proportion to a count it read from the file.
#include "core/mesh_scan.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <algorithm>
#include <vector>

#include "core/limits.h"
#include "core/nff_tokenizer.h"

namespace ct {
namespace {

using nff::Token;

struct Problem {
  Diagnostic diag;
};

class Scanner {
 public:
  explicit Scanner(const io::TextFile& f) : f_(f), tok_(f.data) {}

  [[noreturn]] void fail(const Token& t, std::string msg) const {
    throw Problem{{{f_.path, t.line, t.col}, std::move(msg), io::line_at(f_.data, t.offset)}};
  }
  [[noreturn]] void fail_end(std::string msg) const {
    throw Problem{{{f_.path, tok_.end_line(), tok_.end_col()}, std::move(msg),
                   io::line_at(f_.data, tok_.end_offset())}};
  }
  // For what the whole file lacks: at its end (1:1 when it is empty).
  [[noreturn]] void fail_at_end_of_file(std::string msg) const {
    const SourceLoc end = io::end_of_file(f_);
    throw Problem{{end, std::move(msg), io::line_number_text(f_.data, end.line, end.col)}};
  }

  // The next token of the current line (false at the line's end).
  bool same_line(Token& t) {
    return tok_.peek(t) && !t.first_on_line && (tok_.skip(), true);
  }
  double number(const Token& t, const std::string& what) {
    double v = 0;
    const io::NumberStatus s = io::parse_double(t.text, v);
    if (s != io::NumberStatus::ok)
      fail(t, "expected a number for the " + what + ", " + io::describe_bad_number(t.text, s));
    return v;
  }
  long long integer(const Token& t, const std::string& what) {
    long long v = 0;
    const io::NumberStatus s = io::parse_int64(t.text, v);
    if (s != io::NumberStatus::ok)
      fail(t, "expected an integer for the " + what + ", " + io::describe_bad_number(t.text, s));
    return v;
  }
  bool next(Token& t) { return tok_.next(t); }
  bool peek(Token& t) { return tok_.peek(t); }
  void skip_line() {
    Token t;
    while (same_line(t)) {
    }
  }
  size_t size() const { return f_.data.size(); }

  void obj();
  void off();
  void ply();

 private:
  void ply_binary(size_t data_start, bool big_endian);
  const io::TextFile& f_;
  nff::Tokenizer tok_;

 public:
  struct Property {
    std::string name;
    int size = 0;        // bytes of the scalar or of the list's items
    int count_size = 0;  // > 0 for a list: bytes of its count
    bool is_float = false, count_is_float = false;
    Token declared;  // its name in the header: binary data has no lines to point at
  };
  struct Element {
    std::string name;
    long long count = 0;
    int line = 0;
    std::vector<Property> props;
  };
  std::vector<Element> elements_;
  std::vector<int> face_lines_;
  uint64_t vertices_ = 0, faces_ = 0, corners_ = 0;

 private:
  void off_binary(const Token& header, size_t data_start);
};

// OBJ is line-based: a statement is a keyword and the rest of its line.
void Scanner::obj() {
  static const char* kIgnored[] = {
      "vt", "vp", "bevel", "lod", "ctech", "c_interp", "usemap", "usemtl", "stech",
      "d_interp", "mtllib", "shadow_obj", "trace_obj", "o", "g", "s", "p", "cstype", "deg",
      "step", "bmat", "con", "curv", "curv2", "surf", "parm", "trim", "hole", "scrv", "sp",
      "end", "bsp", "bzp", "cdc", "cdp", "res"};
  long long vertices = 0, faces = 0;
  long long max_index = 0;
  Token max_tok;
  Token t;
  while (next(t)) {
    if (t.text == "v") {
      const Token start = t;
      int n = 0;
      while (same_line(t)) {
        number(t, n < 3 ? std::string("xyz")[static_cast<size_t>(n)] + std::string(" coordinate")
                        : std::string("vertex value"));
        ++n;
      }
      if (n < 3) fail(start, "a vertex (v) needs x y z, got " + std::to_string(n) + " numbers");
      ++vertices;
    } else if (t.text == "vn") {
      // Normals are not used (faces are flat), but a broken one is a broken file.
      const Token start = t;
      int n = 0;
      while (same_line(t)) {
        if (n == 3) fail(t, "a normal (vn) has 3 components (i j k); this is a 4th");
        number(t, std::string(1, "ijk"[n]) + " component of the normal (vn)");
        ++n;
      }
      if (n < 3) fail(start, "a normal (vn) needs i j k, got " + std::to_string(n) + " numbers");
    } else if (t.text == "f") {
      const Token start = t;
      long long n = 0;
      while (same_line(t)) {
        // "i", "i/j", "i//k" or "i/j/k": only the vertex index i matters here.
        const std::string_view ref = t.text.substr(0, t.text.find('/'));
        Token it = t;
        it.text = ref;
        const long long i = integer(it, "vertex index of face corner " + std::to_string(n + 1));
        if (i == 0) fail(t, "OBJ vertex indices start at 1; got 0");
        // i < -vertices, not -i > vertices: -i overflows for the most negative index.
        if (i < 0 && i < -vertices)
          fail(t, "the relative vertex index " + std::to_string(i) + " reaches before the first "
                  "vertex (only " + std::to_string(vertices) + " defined so far)");
        if (i > max_index) {
          max_index = i;
          max_tok = t;
        }
        ++n;
        if (n > kMaxPolygonVertices)
          fail(start, "a face with more than " + std::to_string(kMaxPolygonVertices) + " vertices");
      }
      if (n < 3) fail(start, "a face (f) needs at least 3 vertices, got " + std::to_string(n));
      ++faces;
      corners_ += static_cast<uint64_t>(n);
      face_lines_.push_back(start.line);
    } else {
      bool ignored = false;
      for (const char* k : kIgnored) ignored = ignored || t.text == k;
      if (!ignored)
        fail(t, "unknown OBJ statement " + io::quote(t.text) +
                    "; expected v, f, vt, vn, o, g, s, usemtl, mtllib or a # comment");
      skip_line();
    }
  }
  if (max_index > vertices)
    fail(max_tok, "vertex index " + std::to_string(max_index) + " is out of range: the file has " +
                      std::to_string(vertices) + " vertices");
  if (size() == 0) fail_at_end_of_file("the mesh file is empty");
  // Each face index was checked against the vertices read: faces imply vertices.
  if (faces == 0)
    fail_at_end_of_file("at end of file: the mesh has no faces" +
                        (vertices == 0 ? std::string(" and no vertices")
                         : vertices == 1 ? std::string(", only a vertex")
                                         : ", only " + std::to_string(vertices) + " vertices"));
  vertices_ = static_cast<uint64_t>(vertices);
  faces_ = static_cast<uint64_t>(faces);
}

void Scanner::off() {
  Token t;
  if (!peek(t))
    fail_at_end_of_file(size() == 0 ? "the mesh file is empty: expected an OFF header"
                                    : "at end of file: expected an OFF header");
  const Token header = t;
  bool colors = false, normals = false, texcoords = false;
  if (t.text.size() >= 3 && t.text.substr(t.text.size() - 3) == "OFF") {
    std::string_view pre = t.text.substr(0, t.text.size() - 3);
    if (pre.substr(0, 2) == "ST") texcoords = true, pre.remove_prefix(2);
    if (!pre.empty() && pre[0] == 'C') colors = true, pre.remove_prefix(1);
    if (!pre.empty() && pre[0] == 'N') normals = true, pre.remove_prefix(1);
    if (!pre.empty()) fail(t, "unsupported OFF variant " + io::quote(t.text) + " (4OFF, nOFF?)");
    tok_.skip();
    Token b;
    if (peek(b) && !b.first_on_line && b.text == "BINARY") {
      const size_t nl = f_.data.find('\n', b.offset);
      return off_binary(header, nl == std::string::npos ? size() : nl + 1);  // CGAL reads the rest
    }
  }
  Token tv, tf, te;
  if (!next(tv)) fail_end("the file ends after the OFF header: expected the vertex count");
  const long long nv = integer(tv, "vertex count");
  if (!next(tf)) fail_end("the file ends in the OFF header: expected the face count");
  const long long nf = integer(tf, "face count");
  if (peek(te) && !te.first_on_line) {
    integer(te, "edge count");
    tok_.skip();
  }
  // Each vertex takes at least "0 0 0\n", each face "3 0 1 2\n": counts the file cannot
  // hold are rejected here, before CGAL sizes its arrays by them.
  if (nv < 0 || nf < 0 || nv > static_cast<long long>(size() / 6) ||
      nf > static_cast<long long>(size() / 8))
    fail(tv, "the header declares " + std::string(tv.text) + " vertices and " +
                 std::string(tf.text) + " faces, more than a " + std::to_string(size()) +
                 "-byte file can hold");
  const int extra_max = 3 * normals + 4 * colors + 2 * texcoords;
  for (long long i = 0; i < nv; ++i) {
    if (!next(t))
      fail_end("the file ends after " + std::to_string(i) + " of " + std::to_string(nv) +
               " vertices (header at line " + std::to_string(header.line) + ")");
    const Token start = t;
    number(t, "x coordinate of vertex " + std::to_string(i));
    for (int k = 1; k < 3; ++k) {
      if (!same_line(t)) fail(start, "vertex " + std::to_string(i) + " needs x y z on its line");
      number(t, std::string(1, "xyz"[k]) + " coordinate of vertex " + std::to_string(i));
    }
    int extra = 0;
    while (same_line(t)) {
      number(t, "value of vertex " + std::to_string(i));
      if (++extra > extra_max + 4) fail(t, "too many values on the line of vertex " + std::to_string(i));
    }
  }
  for (long long i = 0; i < nf; ++i) {
    if (!next(t))
      fail_end("the file ends after " + std::to_string(i) + " of " + std::to_string(nf) +
               " faces (header at line " + std::to_string(header.line) + ")");
    const long long k = integer(t, "vertex count of face " + std::to_string(i));
    face_lines_.push_back(t.line);
    if (k < 3) fail(t, "face " + std::to_string(i) + " has " + std::to_string(k) +
                           " vertices; a face needs at least 3");
    if (k > kMaxPolygonVertices)
      fail(t, "face " + std::to_string(i) + " claims " + std::to_string(k) + " vertices (absurd)");
    corners_ += static_cast<uint64_t>(k);
    const Token start = t;
    for (long long j = 0; j < k; ++j) {
      if (!same_line(t))
        fail(start, "face " + std::to_string(i) + " lists fewer than its " + std::to_string(k) +
                        " vertex indices on its line");
      const long long idx = integer(t, "vertex index of face " + std::to_string(i));
      if (idx < 0 || idx >= nv)
        fail(t, "vertex index " + std::to_string(idx) + " is out of range 0.." +
                    std::to_string(nv - 1));
    }
    int extra = 0;
    while (same_line(t)) {
      number(t, "colour value of face " + std::to_string(i));
      if (++extra > 4) fail(t, "too many values on the line of face " + std::to_string(i));
    }
  }
  if (nv == 0 || nf == 0) fail(tv, "the mesh has no vertices or no faces");
  vertices_ = static_cast<uint64_t>(nv);
  faces_ = static_cast<uint64_t>(nf);
}

// Binary OFF (read by CGAL): the header's counts, big-endian int32, must fit the file
// before CGAL sizes its arrays by them: a vertex takes 12 bytes (3 floats), a face at
// least 16 (its count, 3 indices; then its colour count). The counts follow the header
// line in binary, so errors about them point at that line.
void Scanner::off_binary(const Token& header, size_t pos) {
  if (size() - pos < 12) fail(header, "the binary OFF file ends in its header (vertex, face and edge counts)");
  int32_t counts[3];
  for (int i = 0; i < 3; ++i) {
    const unsigned char* b = reinterpret_cast<const unsigned char*>(f_.data.data() + pos + 4 * i);
    counts[i] = static_cast<int32_t>(uint32_t{b[0]} << 24 | uint32_t{b[1]} << 16 | uint32_t{b[2]} << 8 | b[3]);
  }
  const uint64_t remaining = size() - pos - 12;
  if (counts[0] <= 0 || counts[1] <= 0 ||
      static_cast<uint64_t>(counts[0]) * 12 + static_cast<uint64_t>(counts[1]) * 16 > remaining)
    fail(header, "the binary OFF header declares " + std::to_string(counts[0]) + " vertices and " +
              std::to_string(counts[1]) + " faces, more than the " + std::to_string(remaining) +
              " bytes after it can hold (or none)");
  vertices_ = static_cast<uint64_t>(counts[0]);
  faces_ = static_cast<uint64_t>(counts[1]);
  corners_ = 3 * faces_;
}


static int ply_type_size(std::string_view t, bool& is_float) {
  is_float = t == "float" || t == "float32" || t == "double" || t == "float64";
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

void Scanner::ply() {
  Token t;
  if (!next(t))
    fail_at_end_of_file(size() == 0 ? "the mesh file is empty: expected 'ply'"
                                    : "at end of file: expected 'ply'");
  if (t.text != "ply") fail(t, "a PLY file starts with 'ply', got " + io::quote(t.text));
  if (!next(t) || t.text != "format") fail(t, "expected the 'format' line after 'ply'");
  Token fmt;
  if (!same_line(fmt)) fail(t, "the format line needs ascii, binary_little_endian or binary_big_endian");
  const bool ascii = fmt.text == "ascii";
  const bool big = fmt.text == "binary_big_endian";
  if (!ascii && !big && fmt.text != "binary_little_endian")
    fail(fmt, "unknown PLY format " + io::quote(fmt.text) +
                  "; expected ascii, binary_little_endian or binary_big_endian");
  skip_line();
  size_t data_start = 0;
  Token end_header;
  for (;;) {
    if (!next(t)) fail_end("the file ends inside the PLY header: expected 'end_header'");
    if (t.text == "comment" || t.text == "obj_info") {
      skip_line();
    } else if (t.text == "element") {
      Element e;
      Token name, count;
      if (!same_line(name) || !same_line(count)) fail(t, "expected 'element <name> <count>'");
      e.name = std::string(name.text);
      e.count = integer(count, "count of element '" + e.name + "'");
      e.line = t.line;
      if (e.count < 0) fail(count, "a negative element count");
      elements_.push_back(std::move(e));
      skip_line();
    } else if (t.text == "property") {
      if (elements_.empty()) fail(t, "a property before any element");
      Property p;
      Token type;
      if (!same_line(type)) fail(t, "expected 'property <type> <name>'");
      if (type.text == "list") {
        Token ct, it;
        if (!same_line(ct) || !same_line(it)) fail(t, "expected 'property list <count type> <item type> <name>'");
        p.count_size = ply_type_size(ct.text, p.count_is_float);
        if (!p.count_size) fail(ct, "unknown PLY type " + io::quote(ct.text));
        p.size = ply_type_size(it.text, p.is_float);
        if (!p.size) fail(it, "unknown PLY type " + io::quote(it.text));
      } else {
        p.size = ply_type_size(type.text, p.is_float);
        if (!p.size)
          fail(type, "unknown PLY type " + io::quote(type.text) +
                         "; expected char, uchar, short, ushort, int, uint, float, double or list");
      }
      Token name;
      if (!same_line(name)) fail(t, "the property has no name");
      p.name = std::string(name.text);
      p.declared = name;
      // CGAL's reader takes a vertex coordinate only as a float or a double (another type
      // makes it dereference a null pointer).
      if (elements_.back().name == "vertex" && (p.name == "x" || p.name == "y" || p.name == "z") &&
          (p.count_size || !p.is_float))
        fail(name, "vertex coordinate '" + p.name + "' must be a float or a double property, got " +
                       io::quote(type.text));
      elements_.back().props.push_back(std::move(p));
      skip_line();
    } else if (t.text == "end_header") {
      end_header = t;
      const size_t nl = f_.data.find('\n', t.offset);
      data_start = nl == std::string_view::npos ? size() : nl + 1;
      break;
    } else {
      fail(t, "unknown PLY header line " + io::quote(t.text) +
                  "; expected comment, element, property or end_header");
    }
  }
  const Element* vertex = nullptr;
  for (const Element& e : elements_)
    if (e.name == "vertex") vertex = &e;
  if (!vertex) fail(end_header, "the PLY header ends without a vertex element");
  const long long nv = vertex->count;
  if (nv == 0)
    throw Problem{{{f_.path, vertex->line, 0}, "the PLY file has no vertices (element 'vertex' 0)",
                   io::line_number_text(f_.data, vertex->line, 0)}};
  vertices_ = static_cast<uint64_t>(nv);
  for (const Element& e : elements_)
    if (e.name == "face") faces_ = static_cast<uint64_t>(e.count);
  // A row takes at least one byte per value (two in ASCII): counts beyond that are lies.
  // A row of no values still counts one byte, so that a huge count of empty rows is refused
  // here instead of being read, each in no time, for hours.
  const size_t remaining = size() - data_start;
  for (const Element& e : elements_) {
    size_t row = 0;
    for (const Property& p : e.props) row += static_cast<size_t>(p.count_size ? p.count_size : p.size);
    if (ascii) row = 2 * e.props.size();
    row = std::max<size_t>(row, 1);
    if (static_cast<unsigned long long>(e.count) > remaining / row)
      throw Problem{{{f_.path, e.line, 0},
                     "element '" + e.name + "' declares " + std::to_string(e.count) +
                         " rows, more than the rest of the file can hold",
                     io::line_number_text(f_.data, e.line, 0)}};
  }
  if (!ascii) return ply_binary(data_start, big);
  for (const Element& e : elements_) {
    const bool faces = e.name == "face";
    for (long long r = 0; r < e.count; ++r) {
      Token row;
      if (faces && peek(row)) face_lines_.push_back(row.line);
      const std::string where = "element '" + e.name + "' row " + std::to_string(r + 1) + " of " +
                                std::to_string(e.count) + " (declared at line " + std::to_string(e.line) + ")";
      for (const Property& p : e.props) {
        if (!next(t)) fail_end("the file ends in " + where + ": expected " + p.name);
        if (p.count_size) {
          const long long k = integer(t, "list count of " + p.name + " in " + where);
          if (k < 0 || k > kMaxPolygonVertices) fail(t, "absurd list count " + std::to_string(k) + " in " + where);
          const bool indices = faces && (p.name == "vertex_indices" || p.name == "vertex_index");
          if (indices && k < 3) fail(t, "a face needs at least 3 vertices, got " + std::to_string(k));
          if (indices) corners_ += static_cast<uint64_t>(k);
          for (long long j = 0; j < k; ++j) {
            if (!next(t)) fail_end("the file ends in " + where + ": expected item " + std::to_string(j + 1) + " of " + p.name);
            if (indices) {
              const long long idx = integer(t, "vertex index in " + where);
              if (idx < 0 || idx >= nv)
                fail(t, "vertex index " + std::to_string(idx) + " is out of range 0.." + std::to_string(nv - 1));
            } else {
              number(t, p.name + " in " + where);
            }
          }
        } else {
          number(t, p.name + " in " + where);
        }
      }
    }
  }
}

template <typename T>
static double read_scalar(const char* p, bool big) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  const uint16_t one = 1;
  const bool host_big = *reinterpret_cast<const unsigned char*>(&one) == 0;
  if (big != host_big)
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  T v;
  std::memcpy(&v, b, sizeof(T));
  return static_cast<double>(v);
}

static double read_count(const char* p, int size, bool is_float, bool big) {
  if (is_float) return size == 4 ? read_scalar<float>(p, big) : read_scalar<double>(p, big);
  switch (size) {
    case 1: return static_cast<unsigned char>(*p);
    case 2: return read_scalar<uint16_t>(p, big);
    case 4: return read_scalar<int32_t>(p, big);
    default: return read_scalar<int64_t>(p, big);
  }
}

void Scanner::ply_binary(size_t pos, bool big) {
  const char* d = f_.data.data();
  const size_t n = size();
  for (const Element& e : elements_) {
    for (long long r = 0; r < e.count; ++r) {
      auto where = [&](const Property& p) {
        return "element '" + e.name + "' row " + std::to_string(r + 1) + " of " +
               std::to_string(e.count) + " (binary data at byte " + std::to_string(pos) +
               "; the line shown declares property '" + p.name + "')";
      };
      for (const Property& p : e.props) {
        if (!p.count_size) {
          if (n - pos < static_cast<size_t>(p.size)) fail(p.declared, "the file ends in " + where(p));
          if (p.is_float) {
            const double v = p.size == 4 ? read_scalar<float>(d + pos, big) : read_scalar<double>(d + pos, big);
            if (!std::isfinite(v)) fail(p.declared, p.name + " is not finite in " + where(p));
          }
          pos += static_cast<size_t>(p.size);
          continue;
        }
        if (n - pos < static_cast<size_t>(p.count_size)) fail(p.declared, "the file ends in " + where(p));
        const double k = read_count(d + pos, p.count_size, p.count_is_float, big);
        if (!(k >= 0 && k <= kMaxPolygonVertices))
          fail(p.declared, "absurd list count in " + where(p));
        pos += static_cast<size_t>(p.count_size);
        if (e.name == "face") corners_ += static_cast<uint64_t>(k);
        const size_t bytes = static_cast<size_t>(k) * static_cast<size_t>(p.size);
        if (n - pos < bytes) fail(p.declared, "the file ends in " + where(p));
        pos += bytes;
      }
    }
  }
}

}  // namespace

MeshScan scan_mesh_file(const io::TextFile& file, const std::string& ext) {
  Scanner s(file);
  MeshScan result;
  try {
    if (ext == "obj") s.obj();
    else if (ext == "off") s.off();
    else s.ply();
  } catch (const Problem& p) {
    result.problem = p.diag;
  }
  result.face_lines = std::move(s.face_lines_);
  result.vertices = s.vertices_;
  result.faces = s.faces_;
  result.corners = std::max(s.corners_, 3 * s.faces_);
  return result;
}

}  // namespace ct
