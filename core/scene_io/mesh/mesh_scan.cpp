// Mesh file checker (OBJ, OFF, PLY): see mesh_scan.h. Each scanner stops at the first
// problem; none allocates in proportion to a count it read from the file.
#include "core/scene_io/mesh/mesh_scan.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "core/limits.h"
#include "core/scene_io/nff_tokenizer.h"

namespace ct {
namespace {

using nff::Token;

struct Problem {
  Diagnostic diag;
};

class Scanner {
 public:
  explicit Scanner(const io::TextFile& f) : f_(f), tok_(f.data) {}

  void obj();
  void off();
  void ply();

  // What the scan found (read also after a problem: the counts so far).
  std::vector<int> face_lines_;
  uint64_t vertices_ = 0, faces_ = 0, corners_ = 0;

 private:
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
  // An OBJ file's counts so far: indices are checked against them as faces come.
  struct ObjCounts {
    long long vertices = 0, faces = 0;
    long long max_index = 0;
    Token max_tok;  // where max_index is
  };

  [[noreturn]] void fail(const Token& t, std::string msg) const {
    throw Problem{{{f_.path, t.line, t.col}, std::move(msg), io::line_at(f_.data, t.offset)}};
  }
  [[noreturn]] void fail_end(std::string msg) const {
    throw Problem{
        {{f_.path, tok_.end_line(), tok_.end_col()}, std::move(msg), io::line_at(f_.data, tok_.end_offset())}};
  }
  // At a header line as a whole (no column).
  [[noreturn]] void fail_line(int line, std::string msg) const {
    throw Problem{{{f_.path, line, 0}, std::move(msg), io::line_number_text(f_.data, line, 0)}};
  }
  // For what the whole file lacks: at its end (1:1 when it is empty).
  [[noreturn]] void fail_at_end_of_file(std::string msg) const {
    const SourceLoc end = io::end_of_file(f_);
    throw Problem{{end, std::move(msg), io::line_number_text(f_.data, end.line, end.col)}};
  }

  // The next token of the current line (false at the line's end).
  bool same_line(Token& t) { return tok_.peek(t) && !t.first_on_line && (tok_.skip(), true); }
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

  void obj_vertex(const Token& start);
  void obj_normal(const Token& start);
  void obj_face(const Token& start, ObjCounts& counts);

  void off_vertices(long long count, int extra_values, const Token& header);
  void off_faces(long long count, long long vertices, const Token& header);
  void off_binary(const Token& header, size_t data_start);

  bool ply_format();    // true for ASCII; sets big_endian_
  size_t ply_header();  // the offset where the data starts
  void ply_element(const Token& start);
  void ply_property(const Token& start);
  long long ply_vertex_count(const Token& end_header);
  void ply_check_row_counts(size_t data_start, bool ascii) const;
  void ply_ascii(long long vertices);
  void ply_ascii_value(const Property& p, const Token& t, const std::string& where);
  void ply_ascii_list(const Property& p, const Token& count, bool face_indices, long long vertices,
                      const std::string& where);
  void ply_binary(size_t data_start);

  const io::TextFile& f_;
  nff::Tokenizer tok_;
  std::vector<Element> elements_;
  bool big_endian_ = false;
};

// OBJ is line-based: a statement is a keyword and the rest of its line.
void Scanner::obj() {
  static const char* kIgnored[] = {"vt",        "vp",     "bevel", "lod",      "ctech",  "c_interp",
                                   "usemap",    "usemtl", "stech", "d_interp", "mtllib", "shadow_obj",
                                   "trace_obj", "o",      "g",     "s",        "p",      "cstype",
                                   "deg",       "step",   "bmat",  "con",      "curv",   "curv2",
                                   "surf",      "parm",   "trim",  "hole",     "scrv",   "sp",
                                   "end",       "bsp",    "bzp",   "cdc",      "cdp",    "res"};
  ObjCounts counts;
  Token t;
  while (next(t)) {
    if (t.text == "v") {
      obj_vertex(t);
      ++counts.vertices;
    } else if (t.text == "vn") {
      obj_normal(t);
    } else if (t.text == "f") {
      obj_face(t, counts);
    } else {
      bool ignored = false;
      for (const char* k : kIgnored) ignored = ignored || t.text == k;
      if (!ignored)
        fail(t, "unknown OBJ statement " + io::quote(t.text) +
                    "; expected v, f, vt, vn, o, g, s, usemtl, mtllib or a # comment");
      skip_line();
    }
  }
  if (counts.max_index > counts.vertices)
    fail(counts.max_tok, "vertex index " + std::to_string(counts.max_index) + " is out of range: the file has " +
                             std::to_string(counts.vertices) + " vertices");
  if (size() == 0) fail_at_end_of_file("the mesh file is empty");
  // Each face index was checked against the vertices read: faces imply vertices.
  if (counts.faces == 0)
    fail_at_end_of_file("at end of file: the mesh has no faces" +
                        (counts.vertices == 0   ? std::string(" and no vertices")
                         : counts.vertices == 1 ? std::string(", only a vertex")
                                                : ", only " + std::to_string(counts.vertices) + " vertices"));
  vertices_ = static_cast<uint64_t>(counts.vertices);
  faces_ = static_cast<uint64_t>(counts.faces);
}

void Scanner::obj_vertex(const Token& start) {
  Token t;
  int n = 0;
  while (same_line(t)) {
    number(t, n < 3 ? std::string("xyz")[static_cast<size_t>(n)] + std::string(" coordinate")
                    : std::string("vertex value"));
    ++n;
  }
  if (n < 3) fail(start, "a vertex (v) needs x y z, got " + std::to_string(n) + " numbers");
}

// Normals are not used (faces are flat), but a broken one is a broken file.
void Scanner::obj_normal(const Token& start) {
  Token t;
  int n = 0;
  while (same_line(t)) {
    if (n == 3) fail(t, "a normal (vn) has 3 components (i j k); this is a 4th");
    number(t, std::string(1, "ijk"[n]) + " component of the normal (vn)");
    ++n;
  }
  if (n < 3) fail(start, "a normal (vn) needs i j k, got " + std::to_string(n) + " numbers");
}

void Scanner::obj_face(const Token& start, ObjCounts& counts) {
  Token t;
  long long n = 0;
  while (same_line(t)) {
    // "i", "i/j", "i//k" or "i/j/k": only the vertex index i matters here.
    const std::string_view ref = t.text.substr(0, t.text.find('/'));
    Token it = t;
    it.text = ref;
    const long long i = integer(it, "vertex index of face corner " + std::to_string(n + 1));
    if (i == 0) fail(t, "OBJ vertex indices start at 1; got 0");
    // i < -vertices, not -i > vertices: -i overflows for the most negative index.
    if (i < 0 && i < -counts.vertices)
      fail(t, "the relative vertex index " + std::to_string(i) +
                  " reaches before the first "
                  "vertex (only " +
                  std::to_string(counts.vertices) + " defined so far)");
    if (i > counts.max_index) {
      counts.max_index = i;
      counts.max_tok = t;
    }
    ++n;
    if (n > kMaxPolygonVertices)
      fail(start, "a face with more than " + std::to_string(kMaxPolygonVertices) + " vertices");
  }
  if (n < 3) fail(start, "a face (f) needs at least 3 vertices, got " + std::to_string(n));
  ++counts.faces;
  corners_ += static_cast<uint64_t>(n);
  face_lines_.push_back(start.line);
}

// The header ("OFF", "COFF", "NOFF", "STOFF"... or none) and its counts, then the vertices
// and faces; a binary OFF only has its counts checked (CGAL reads the rest).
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
      return off_binary(header, nl == std::string::npos ? size() : nl + 1);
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
  if (nv < 0 || nf < 0 || nv > static_cast<long long>(size() / 6) || nf > static_cast<long long>(size() / 8))
    fail(tv, "the header declares " + std::string(tv.text) + " vertices and " + std::string(tf.text) +
                 " faces, more than a " + std::to_string(size()) + "-byte file can hold");
  off_vertices(nv, 3 * normals + 4 * colors + 2 * texcoords, header);
  off_faces(nf, nv, header);
  if (nv == 0 || nf == 0) fail(tv, "the mesh has no vertices or no faces");
  vertices_ = static_cast<uint64_t>(nv);
  faces_ = static_cast<uint64_t>(nf);
}

// Each vertex on its line: x y z, then at most `extra_values` + 4 more numbers.
void Scanner::off_vertices(long long count, int extra_values, const Token& header) {
  Token t;
  for (long long i = 0; i < count; ++i) {
    if (!next(t))
      fail_end("the file ends after " + std::to_string(i) + " of " + std::to_string(count) +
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
      if (++extra > extra_values + 4) fail(t, "too many values on the line of vertex " + std::to_string(i));
    }
  }
}

// Each face on its line: its vertex count k, k indices, then up to 4 colour values.
void Scanner::off_faces(long long count, long long vertices, const Token& header) {
  Token t;
  for (long long i = 0; i < count; ++i) {
    if (!next(t))
      fail_end("the file ends after " + std::to_string(i) + " of " + std::to_string(count) +
               " faces (header at line " + std::to_string(header.line) + ")");
    const long long k = integer(t, "vertex count of face " + std::to_string(i));
    face_lines_.push_back(t.line);
    if (k < 3)
      fail(t, "face " + std::to_string(i) + " has " + std::to_string(k) + " vertices; a face needs at least 3");
    if (k > kMaxPolygonVertices)
      fail(t, "face " + std::to_string(i) + " claims " + std::to_string(k) + " vertices (absurd)");
    corners_ += static_cast<uint64_t>(k);
    const Token start = t;
    for (long long j = 0; j < k; ++j) {
      if (!same_line(t))
        fail(start, "face " + std::to_string(i) + " lists fewer than its " + std::to_string(k) +
                        " vertex indices on its line");
      const long long idx = integer(t, "vertex index of face " + std::to_string(i));
      if (idx < 0 || idx >= vertices)
        fail(t, "vertex index " + std::to_string(idx) + " is out of range 0.." + std::to_string(vertices - 1));
    }
    int extra = 0;
    while (same_line(t)) {
      number(t, "colour value of face " + std::to_string(i));
      if (++extra > 4) fail(t, "too many values on the line of face " + std::to_string(i));
    }
  }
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
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

// The header (format, elements and their properties), the counts it declares against the
// file's size, then the rows: ASCII ones token by token, binary ones by their sizes.
void Scanner::ply() {
  const bool ascii = ply_format();
  const size_t data_start = ply_header();
  ply_check_row_counts(data_start, ascii);
  if (ascii) ply_ascii(static_cast<long long>(vertices_));
  else
    ply_binary(data_start);
}

// "ply" and the format line.
bool Scanner::ply_format() {
  Token t;
  if (!next(t))
    fail_at_end_of_file(size() == 0 ? "the mesh file is empty: expected 'ply'" : "at end of file: expected 'ply'");
  if (t.text != "ply") fail(t, "a PLY file starts with 'ply', got " + io::quote(t.text));
  if (!next(t) || t.text != "format") fail(t, "expected the 'format' line after 'ply'");
  Token fmt;
  if (!same_line(fmt)) fail(t, "the format line needs ascii, binary_little_endian or binary_big_endian");
  const bool ascii = fmt.text == "ascii";
  big_endian_ = fmt.text == "binary_big_endian";
  if (!ascii && !big_endian_ && fmt.text != "binary_little_endian")
    fail(fmt,
         "unknown PLY format " + io::quote(fmt.text) + "; expected ascii, binary_little_endian or binary_big_endian");
  skip_line();
  return ascii;
}

// The header's lines up to end_header; sets the vertex and face counts.
size_t Scanner::ply_header() {
  Token t;
  for (;;) {
    if (!next(t)) fail_end("the file ends inside the PLY header: expected 'end_header'");
    if (t.text == "comment" || t.text == "obj_info") {
      skip_line();
    } else if (t.text == "element") {
      ply_element(t);
    } else if (t.text == "property") {
      ply_property(t);
    } else if (t.text == "end_header") {
      break;
    } else {
      fail(t, "unknown PLY header line " + io::quote(t.text) + "; expected comment, element, property or end_header");
    }
  }
  vertices_ = static_cast<uint64_t>(ply_vertex_count(t));
  for (const Element& e : elements_)
    if (e.name == "face") faces_ = static_cast<uint64_t>(e.count);
  const size_t nl = f_.data.find('\n', t.offset);
  return nl == std::string_view::npos ? size() : nl + 1;
}

void Scanner::ply_element(const Token& start) {
  Element e;
  Token name, count;
  if (!same_line(name) || !same_line(count)) fail(start, "expected 'element <name> <count>'");
  e.name = std::string(name.text);
  e.count = integer(count, "count of element '" + e.name + "'");
  e.line = start.line;
  if (e.count < 0) fail(count, "a negative element count");
  elements_.push_back(std::move(e));
  skip_line();
}

void Scanner::ply_property(const Token& start) {
  if (elements_.empty()) fail(start, "a property before any element");
  Property p;
  Token type;
  if (!same_line(type)) fail(start, "expected 'property <type> <name>'");
  if (type.text == "list") {
    Token ct, it;
    if (!same_line(ct) || !same_line(it)) fail(start, "expected 'property list <count type> <item type> <name>'");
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
  if (!same_line(name)) fail(start, "the property has no name");
  p.name = std::string(name.text);
  p.declared = name;
  // CGAL's reader takes a vertex coordinate only as a float or a double (another type
  // makes it dereference a null pointer).
  if (elements_.back().name == "vertex" && (p.name == "x" || p.name == "y" || p.name == "z") &&
      (p.count_size || !p.is_float))
    fail(name,
         "vertex coordinate '" + p.name + "' must be a float or a double property, got " + io::quote(type.text));
  elements_.back().props.push_back(std::move(p));
  skip_line();
}

// The count of the (last) vertex element, which must exist and be positive.
long long Scanner::ply_vertex_count(const Token& end_header) {
  const Element* vertex = nullptr;
  for (const Element& e : elements_)
    if (e.name == "vertex") vertex = &e;
  if (!vertex) fail(end_header, "the PLY header ends without a vertex element");
  if (vertex->count == 0) fail_line(vertex->line, "the PLY file has no vertices (element 'vertex' 0)");
  return vertex->count;
}

// A row takes at least one byte per value (two in ASCII): counts beyond that are lies.
// A row of no values still counts one byte, so that a huge count of empty rows is refused
// here instead of being read, each in no time, for hours.
void Scanner::ply_check_row_counts(size_t data_start, bool ascii) const {
  const size_t remaining = size() - data_start;
  for (const Element& e : elements_) {
    size_t row = 0;
    for (const Property& p : e.props) row += static_cast<size_t>(p.count_size ? p.count_size : p.size);
    if (ascii) row = 2 * e.props.size();
    row = std::max<size_t>(row, 1);
    if (static_cast<unsigned long long>(e.count) > remaining / row)
      fail_line(e.line, "element '" + e.name + "' declares " + std::to_string(e.count) +
                            " rows, more than the rest of the file can hold");
  }
}

void Scanner::ply_ascii(long long vertices) {
  Token t;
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
          const bool indices = faces && (p.name == "vertex_indices" || p.name == "vertex_index");
          ply_ascii_list(p, t, indices, vertices, where);
        } else {
          ply_ascii_value(p, t, where);
        }
      }
    }
  }
}

// A number CGAL can read as the property's type: a float beyond float's range makes its
// stream fail, with no reason given.
void Scanner::ply_ascii_value(const Property& p, const Token& t, const std::string& where) {
  const double v = number(t, p.name + " in " + where);
  if (p.is_float && p.size == 4 && !(std::fabs(v) <= std::numeric_limits<float>::max()))
    fail(t, "expected a float for the " + p.name + " in " + where + ", got " + io::quote(t.text) +
                ", beyond a float's range (the header declares it float)");
}

// A list's items after its count; a face's vertex indices are checked against the vertices.
void Scanner::ply_ascii_list(const Property& p, const Token& count, bool face_indices, long long vertices,
                             const std::string& where) {
  const long long k = integer(count, "list count of " + p.name + " in " + where);
  if (k < 0 || k > kMaxPolygonVertices) fail(count, "absurd list count " + std::to_string(k) + " in " + where);
  if (face_indices && k < 3) fail(count, "a face needs at least 3 vertices, got " + std::to_string(k));
  if (face_indices) corners_ += static_cast<uint64_t>(k);
  Token t;
  for (long long j = 0; j < k; ++j) {
    if (!next(t))
      fail_end("the file ends in " + where + ": expected item " + std::to_string(j + 1) + " of " + p.name);
    if (face_indices) {
      const long long idx = integer(t, "vertex index in " + where);
      if (idx < 0 || idx >= vertices)
        fail(t, "vertex index " + std::to_string(idx) + " is out of range 0.." + std::to_string(vertices - 1));
    } else {
      ply_ascii_value(p, t, where);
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

// Every row's size, list counts in range and floats finite (CGAL would take NaN).
void Scanner::ply_binary(size_t pos) {
  const bool big = big_endian_;
  const char* d = f_.data.data();
  const size_t n = size();
  for (const Element& e : elements_) {
    for (long long r = 0; r < e.count; ++r) {
      auto where = [&](const Property& p) {
        return "element '" + e.name + "' row " + std::to_string(r + 1) + " of " + std::to_string(e.count) +
               " (binary data at byte " + std::to_string(pos) + "; the line shown declares property '" + p.name +
               "')";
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
        if (!(k >= 0 && k <= kMaxPolygonVertices)) fail(p.declared, "absurd list count in " + where(p));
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
    else if (ext == "off")
      s.off();
    else
      s.ply();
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
