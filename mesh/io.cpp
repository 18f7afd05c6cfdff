#include "mesh/io.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "mesh/atomic_file.hpp"
#include "mesh/error.hpp"

namespace blankflat {

namespace fs = std::filesystem;

// Binary STL and PLY are little-endian; values are copied as they lie in memory.
static_assert(std::endian::native == std::endian::little, "mesh I/O assumes a little-endian host");

namespace {

std::string quoted(const fs::path& path) { return "'" + path.string() + "'"; }

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw Error(quoted(file) + ": " + what, ErrorCode::damaged_file);
}

[[noreturn]] void truncated(const fs::path& file, const std::string& where) {
  fail(file, "the file is truncated (" + where + "); it was probably not written completely");
}

void check_readable(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) {
    throw Error("cannot read " + quoted(path) + ": the file does not exist", ErrorCode::unreadable);
  }
  if (fs::is_directory(status)) {
    throw Error("cannot read " + quoted(path) + ": it is a folder, not a mesh file",
                ErrorCode::unreadable);
  }
}

// Reads at most `limit` bytes (all when limit is 0) and the file's full size.
std::string read_bytes(const fs::path& path, std::uintmax_t limit, std::uintmax_t* size) {
  check_readable(path);
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in)
    throw Error("cannot open " + quoted(path) + ": check its permissions", ErrorCode::unreadable);
  const auto end = in.tellg();
  if (end < 0)
    throw Error("cannot read " + quoted(path) + ": it is not a regular file",
                ErrorCode::unreadable);
  *size = static_cast<std::uintmax_t>(end);
  if (*size == 0)
    throw Error("cannot read " + quoted(path) + ": the file is empty", ErrorCode::unreadable);
  const std::uintmax_t n = limit == 0 ? *size : std::min(limit, *size);
  std::string data(static_cast<size_t>(n), '\0');
  in.seekg(0);
  in.read(data.data(), static_cast<std::streamsize>(n));
  if (!in)
    throw Error("reading " + quoted(path) + " failed: " + "an input/output error",
                ErrorCode::unreadable);
  return data;
}

bool starts_with_word(std::string_view text, std::string_view word) {
  const size_t i = text.find_first_not_of(" \t\r\n");
  return i != std::string_view::npos && text.substr(i, word.size()) == word;
}

std::uint32_t binary_stl_count(std::string_view head) {
  std::uint32_t n = 0;
  std::memcpy(&n, head.data() + 80, 4);
  return n;
}

// The format of a file from its extension and the first bytes of its content.
MeshFormat format_of(const fs::path& path, std::string_view head, std::uintmax_t size) {
  const std::string ext = lower_extension(path);
  const bool has_nul = head.substr(0, 4096).find('\0') != std::string_view::npos;
  if (ext == ".stl") {
    if (size >= 84 && 84 + 50 * std::uintmax_t{binary_stl_count(head)} == size) {
      return MeshFormat::stl_binary;
    }
    // A binary header may also start with "solid"; NUL bytes give it away.
    if (starts_with_word(head, "solid") && !has_nul) return MeshFormat::stl_ascii;
    // Binary STL data nearly always holds NUL bytes (zero coordinates, padding); text that
    // does not start with "solid" is another format under the wrong name (shorter than a
    // binary header, it is reported as a cut binary STL).
    if (!has_nul && size >= 84) {
      fail(path,
           "not an STL file: it does not start with 'solid' (ASCII STL) and its size does not "
           "match a binary STL's triangle count; check the file's format and extension");
    }
    return MeshFormat::stl_binary;
  }
  if (ext == ".ply") {
    if (head.substr(0, 4) != "ply\n" && head.substr(0, 5) != "ply\r\n") {
      fail(path, "not a PLY file: the first line is not 'ply'");
    }
    const size_t at = head.find("\nformat ");
    if (at == std::string_view::npos) fail(path, "the PLY header has no 'format' line");
    const std::string_view kind = head.substr(at + 8, 21);
    if (kind.starts_with("ascii")) return MeshFormat::ply_ascii;
    if (kind.starts_with("binary_little_endian")) return MeshFormat::ply_binary;
    if (kind.starts_with("binary_big_endian")) {
      fail(path, "big-endian binary PLY is not supported; save it as ASCII or little-endian");
    }
    fail(path, "the PLY header names an unknown format (expected ascii or binary_little_endian)");
  }
  if (ext == ".obj" || ext == ".off") {
    if (has_nul) fail(path, "the file holds binary data, not " + ext.substr(1) + " text");
    return ext == ".obj" ? MeshFormat::obj : MeshFormat::off;
  }
  throw Error(quoted(path) + ": unknown mesh format '" + ext + "'; use .obj, .off, .stl or .ply",
              ErrorCode::unreadable);
}

// ---------------------------------------------------------------------------------------
// Text parsing: a cursor over the whole file that knows its line number.

class Text {
 public:
  Text(const fs::path& file, std::string_view data, bool hash_comments)
      : file_(file), p_(data.data()), end_(data.data() + data.size()), comments_(hash_comments) {}

  bool at_end() const { return p_ == end_; }
  int line() const { return line_; }

  /// The next word on the current line; empty at the end of the line (or a comment).
  std::string_view word() {
    while (p_ != end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r' || *p_ == '\f')) ++p_;
    if (p_ == end_ || *p_ == '\n' || (comments_ && *p_ == '#')) return {};
    const char* start = p_;
    while (p_ != end_ && !is_space(*p_)) ++p_;
    return {start, static_cast<size_t>(p_ - start)};
  }

  /// The next word, moving to following lines when the current one has none left; empty at
  /// the end of the file.
  std::string_view token() {
    for (;;) {
      const std::string_view w = word();
      if (!w.empty() || at_end()) return w;
      next_line();
    }
  }

  /// Skips what is left of the current line.
  void next_line() {
    const char* nl =
        static_cast<const char*>(std::memchr(p_, '\n', static_cast<size_t>(end_ - p_)));
    p_ = nl == nullptr ? end_ : nl + 1;
    if (nl != nullptr) ++line_;
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw Error(quoted(file_) + " line " + std::to_string(line_) + ": " + what,
                ErrorCode::damaged_file);
  }

  // A value missing at the very end of the file means the file was cut short.
  [[noreturn]] void missing(const char* what) const {
    if (at_end()) truncated(file_, "it ends in the middle of line " + std::to_string(line_));
    fail(std::string("expected ") + what + ", found the end of the line");
  }

  double coordinate(std::string_view w, const char* what) const {
    if (w.empty()) missing(what);
    if (w.front() == '+') w.remove_prefix(1);
    double x = 0.0;
    const auto [ptr, ec] = std::from_chars(w.data(), w.data() + w.size(), x);
    if (ec == std::errc::result_out_of_range) {
      fail("coordinate '" + std::string(w) + "' is out of the range of a double");
    }
    if (ec != std::errc{} || ptr != w.data() + w.size()) {
      fail(std::string("expected ") + what + ", found '" + std::string(w) + "'");
    }
    if (!std::isfinite(x)) fail("non-finite coordinate '" + std::string(w) + "'");
    return x;
  }

  long long integer(std::string_view w, const char* what) const {
    if (w.empty()) missing(what);
    if (w.front() == '+') w.remove_prefix(1);
    long long n = 0;
    const auto [ptr, ec] = std::from_chars(w.data(), w.data() + w.size(), n);
    if (ec != std::errc{} || ptr != w.data() + w.size()) {
      fail(std::string("expected ") + what + ", found '" + std::string(w) + "'");
    }
    return n;
  }

  void expect(std::string_view w, std::string_view keyword, const char* where) const {
    if (w.empty()) truncated(file_, std::string("it ends inside ") + where);
    if (w != keyword) {
      fail("expected '" + std::string(keyword) + "', found '" + std::string(w) + "'");
    }
  }

 private:
  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f';
  }

  const fs::path& file_;
  const char* p_;
  const char* end_;
  bool comments_;
  int line_ = 1;
};

// Accumulates the mesh while a reader runs; polygons become fans around their first corner.
struct Builder {
  std::vector<double> xyz;
  std::vector<int> tri;
  std::vector<int> tags;
  std::vector<int> polygon;

  int vertex_count() const { return static_cast<int>(xyz.size() / 3); }
  void vertex(double x, double y, double z) { xyz.insert(xyz.end(), {x, y, z}); }
  void emit_polygon(int tag) {
    for (size_t i = 1; i + 1 < polygon.size(); ++i) {
      tri.insert(tri.end(), {polygon[0], polygon[i], polygon[i + 1]});
      tags.push_back(tag);
    }
    polygon.clear();
  }

  TriMesh finish(const fs::path& file) {
    if (tri.empty()) fail(file, "the file holds no triangles");
    TriMesh m;
    m.V = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
        xyz.data(), vertex_count(), 3);
    m.F = Eigen::Map<const Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>>(
        tri.data(), static_cast<Eigen::Index>(tri.size() / 3), 3);
    m.face_tags =
        Eigen::Map<const Eigen::VectorXi>(tags.data(), static_cast<Eigen::Index>(tags.size()));
    return m;
  }
};

// How many items to reserve room for when a header declares `declared` of them: no more than
// `bytes` could hold at `min_bytes` each, so a lying header cannot make a small file allocate
// gigabytes before it is found to be truncated.
size_t plausible_count(long long declared, size_t bytes, size_t min_bytes) {
  return static_cast<size_t>(
      std::clamp<long long>(declared, 0, static_cast<long long>(bytes / min_bytes)));
}

// "1 vertex", "3 vertices", "2 faces".
std::string count_text(long long n, std::string_view what) {
  const std::string word(what);
  if (n == 1) return "1 " + word;
  return std::to_string(n) + " " + (word == "vertex" ? std::string("vertices") : word + "s");
}

TriMesh read_obj(const fs::path& file, std::string_view data) {
  Text t(file, data, true);
  Builder b;
  while (!t.at_end()) {
    const std::string_view key = t.word();
    if (key == "v") {
      const double x = t.coordinate(t.word(), "3 coordinates after 'v'");
      const double y = t.coordinate(t.word(), "3 coordinates after 'v'");
      const double z = t.coordinate(t.word(), "3 coordinates after 'v'");
      b.vertex(x, y, z);
    } else if (key == "f") {
      for (std::string_view w = t.word(); !w.empty(); w = t.word()) {
        // A corner is v, v/vt, v//vn or v/vt/vn; only v matters here.
        const long long i = t.integer(w.substr(0, w.find('/')), "a vertex index");
        const int nv = b.vertex_count();
        if (i == 0) t.fail("vertex index 0 is invalid (OBJ indices start at 1)");
        const long long v = i > 0 ? i - 1 : nv + i;  // negative: counted back from the last
        if (v < 0 || v >= nv) {
          t.fail("vertex index " + std::to_string(i) + " is out of range (" +
                 count_text(nv, "vertex") + " defined so far)");
        }
        b.polygon.push_back(static_cast<int>(v));
      }
      if (b.polygon.size() < 3) t.fail("a face needs at least 3 vertices");
      b.emit_polygon(kNoFaceTag);
    }
    // Other statements (vt, vn, g, o, s, usemtl, l, ...) carry nothing a TriMesh holds.
    t.next_line();
  }
  return b.finish(file);
}

TriMesh read_off(const fs::path& file, std::string_view data) {
  Text t(file, data, true);
  const std::string_view header = t.token();
  // OFF with optional ST (texture), C (colour), N (normal) prefixes; 4OFF / nOFF are not 3D.
  const bool known =
      header.size() >= 3 && header.ends_with("OFF") &&
      header.substr(0, header.size() - 3).find_first_not_of("STCN") == std::string_view::npos;
  if (!known) t.fail("not an OFF file: it does not start with 'OFF'");
  const auto count = [&](const char* what) {
    const std::string_view w = t.token();
    if (w.empty()) truncated(file, "it ends inside the header");
    if (w == "BINARY") t.fail("binary OFF is not supported; save it as text");
    const long long n = t.integer(w, what);
    if (n < 0 || n > std::numeric_limits<int>::max()) t.fail(std::string("invalid ") + what);
    return n;
  };
  const long long nv = count("the vertex count");
  const long long nf = count("the face count");
  t.word();  // the edge count, unused and sometimes left out
  t.next_line();
  Builder b;
  b.xyz.reserve(3 * plausible_count(nv, data.size(), 6));
  const std::string declared =
      "it declares " + count_text(nv, "vertex") + " and " + count_text(nf, "face");
  for (long long i = 0; i < nv; ++i) {
    const std::string_view first = t.token();
    if (first.empty()) truncated(file, declared + " but ends after " + count_text(i, "vertex"));
    const double x = t.coordinate(first, "3 coordinates");
    const double y = t.coordinate(t.word(), "3 coordinates");
    const double z = t.coordinate(t.word(), "3 coordinates");
    b.vertex(x, y, z);
    t.next_line();  // colours, normals
  }
  for (long long i = 0; i < nf; ++i) {
    const std::string_view first = t.token();
    if (first.empty()) truncated(file, declared + " but ends after " + count_text(i, "face"));
    const long long n = t.integer(first, "the number of corners of a face");
    if (n < 3) t.fail("a face needs at least 3 vertices, this one has " + std::to_string(n));
    for (long long k = 0; k < n; ++k) {
      const long long v = t.integer(t.word(), "a vertex index");
      if (v < 0 || v >= nv) {
        t.fail("vertex index " + std::to_string(v) + " is out of range (the file has " +
               count_text(nv, "vertex") + ")");
      }
      b.polygon.push_back(static_cast<int>(v));
    }
    b.emit_polygon(kNoFaceTag);
    t.next_line();  // face colour
  }
  return b.finish(file);
}

TriMesh read_stl_ascii(const fs::path& file, std::string_view data) {
  Text t(file, data, false);
  Builder b;
  t.expect(t.token(), "solid", "the header");
  t.next_line();  // the solid's name
  for (;;) {
    const std::string_view w = t.token();
    if (w.empty()) truncated(file, "it ends without 'endsolid'");
    if (w == "endsolid") {
      t.next_line();
      const std::string_view more = t.token();  // some files hold several solids
      if (more.empty()) break;
      t.expect(more, "solid", "the file");
      t.next_line();
      continue;
    }
    t.expect(w, "facet", "a facet");
    t.expect(t.token(), "normal", "a facet");
    for (int k = 0; k < 3; ++k) t.coordinate(t.token(), "a normal coordinate");
    t.expect(t.token(), "outer", "a facet");
    t.expect(t.token(), "loop", "a facet");
    for (std::string_view v = t.token(); v != "endloop"; v = t.token()) {
      t.expect(v, "vertex", "a facet");
      const double x = t.coordinate(t.word(), "3 vertex coordinates");
      const double y = t.coordinate(t.word(), "3 vertex coordinates");
      const double z = t.coordinate(t.word(), "3 vertex coordinates");
      b.polygon.push_back(b.vertex_count());
      b.vertex(x, y, z);
    }
    if (b.polygon.size() < 3) t.fail("a facet needs at least 3 vertices");
    b.emit_polygon(kNoFaceTag);
    t.expect(t.token(), "endfacet", "a facet");
  }
  return b.finish(file);
}

TriMesh read_stl_binary(const fs::path& file, std::string_view data) {
  if (data.size() < 84) truncated(file, "a binary STL needs at least 84 bytes");
  const std::uint32_t n = binary_stl_count(data);
  const std::uintmax_t need = 84 + 50 * std::uintmax_t{n};
  if (data.size() < need) {
    truncated(file, "its header declares " + count_text(n, "triangle") + " (" +
                        std::to_string(need) + " bytes) but it has " + std::to_string(data.size()) +
                        " bytes");
  }
  Builder b;
  b.xyz.reserve(9 * size_t{n});
  b.tri.reserve(3 * size_t{n});
  b.tags.reserve(n);
  for (std::uint32_t t = 0; t < n; ++t) {
    float c[9];
    std::memcpy(c, data.data() + 84 + 50 * size_t{t} + 12, sizeof c);  // after the normal
    for (float x : c) {
      if (!std::isfinite(x)) {
        fail(file, "triangle " + std::to_string(t) + " has a non-finite coordinate");
      }
    }
    const int first = b.vertex_count();
    for (int k = 0; k < 3; ++k) b.vertex(c[3 * k], c[3 * k + 1], c[3 * k + 2]);
    b.tri.insert(b.tri.end(), {first, first + 1, first + 2});
    b.tags.push_back(kNoFaceTag);
  }
  return b.finish(file);
}

// ---------------------------------------------------------------------------------------
// PLY

enum class PlyType { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::float32;
  bool list = false;
  PlyType count_type = PlyType::uint8;
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;
};

size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::int8:
    case PlyType::uint8:
      return 1;
    case PlyType::int16:
    case PlyType::uint16:
      return 2;
    case PlyType::int32:
    case PlyType::uint32:
    case PlyType::float32:
      return 4;
    case PlyType::float64:
      return 8;
  }
  return 0;
}

bool ply_type(std::string_view s, PlyType* t) {
  static const std::pair<std::string_view, PlyType> names[] = {
      {"char", PlyType::int8},      {"int8", PlyType::int8},       {"uchar", PlyType::uint8},
      {"uint8", PlyType::uint8},    {"short", PlyType::int16},     {"int16", PlyType::int16},
      {"ushort", PlyType::uint16},  {"uint16", PlyType::uint16},   {"int", PlyType::int32},
      {"int32", PlyType::int32},    {"uint", PlyType::uint32},     {"uint32", PlyType::uint32},
      {"float", PlyType::float32},  {"float32", PlyType::float32}, {"double", PlyType::float64},
      {"float64", PlyType::float64}};
  for (const auto& [name, type] : names) {
    if (s == name) {
      *t = type;
      return true;
    }
  }
  return false;
}

template <class T>
double load(const char* p) {
  T x;
  std::memcpy(&x, p, sizeof x);
  return static_cast<double>(x);
}

double ply_value(PlyType t, const char* p) {
  switch (t) {
    case PlyType::int8:
      return load<std::int8_t>(p);
    case PlyType::uint8:
      return load<std::uint8_t>(p);
    case PlyType::int16:
      return load<std::int16_t>(p);
    case PlyType::uint16:
      return load<std::uint16_t>(p);
    case PlyType::int32:
      return load<std::int32_t>(p);
    case PlyType::uint32:
      return load<std::uint32_t>(p);
    case PlyType::float32:
      return load<float>(p);
    case PlyType::float64:
      return load<double>(p);
  }
  return 0.0;
}

// Reads the header; `body` is set to the offset of the first byte after "end_header".
std::vector<PlyElement> read_ply_header(const fs::path& file, std::string_view data, size_t* body) {
  Text t(file, data, false);
  std::vector<PlyElement> elements;
  t.next_line();  // "ply", checked by format_of
  for (;;) {
    if (t.at_end()) truncated(file, "the header has no 'end_header'");
    const std::string_view key = t.word();
    if (key == "end_header") {
      const size_t nl = data.find('\n', static_cast<size_t>(key.data() - data.data()));
      *body = nl == std::string_view::npos ? data.size() : nl + 1;
      break;
    }
    if (key == "element") {
      PlyElement e;
      e.name = std::string(t.word());
      e.count = t.integer(t.word(), "the element count");
      if (e.name.empty() || e.count < 0) t.fail("malformed element line");
      elements.push_back(std::move(e));
    } else if (key == "property") {
      if (elements.empty()) t.fail("a property comes before any element");
      PlyProperty p;
      std::string_view type = t.word();
      if (type == "list") {
        p.list = true;
        if (!ply_type(t.word(), &p.count_type)) t.fail("unknown list count type");
        type = t.word();
      }
      if (!ply_type(type, &p.type)) t.fail("unknown property type '" + std::string(type) + "'");
      p.name = std::string(t.word());
      if (p.name.empty()) t.fail("a property has no name");
      elements.back().properties.push_back(std::move(p));
    } else if (key != "format" && key != "comment" && key != "obj_info" && !key.empty()) {
      t.fail("unexpected '" + std::string(key) + "' in the PLY header");
    }
    t.next_line();
  }
  return elements;
}

TriMesh read_ply(const fs::path& file, std::string_view data, bool binary) {
  size_t body = 0;
  const std::vector<PlyElement> elements = read_ply_header(file, data, &body);
  auto find = [&](std::string_view name) -> const PlyElement* {
    for (const PlyElement& e : elements) {
      if (e.name == name) return &e;
    }
    return nullptr;
  };
  const PlyElement* vertex = find("vertex");
  const PlyElement* face = find("face");
  if (vertex == nullptr || face == nullptr) {
    fail(file, "the PLY header declares no 'vertex' or no 'face' element");
  }
  // Which property of each element feeds which slot: x, y, z for vertices; the index list and
  // tag for faces.
  auto slot_of = [](const PlyElement& e, std::initializer_list<std::string_view> names) {
    for (size_t i = 0; i < e.properties.size(); ++i) {
      for (std::string_view n : names) {
        if (e.properties[i].name == n) return static_cast<int>(i);
      }
    }
    return -1;
  };
  const int px = slot_of(*vertex, {"x"}), py = slot_of(*vertex, {"y"}),
            pz = slot_of(*vertex, {"z"});
  const int pindex = slot_of(*face, {"vertex_indices", "vertex_index"});
  const int ptag = slot_of(*face, {"tag"});
  if (px < 0 || py < 0 || pz < 0 || vertex->properties[px].list || vertex->properties[py].list ||
      vertex->properties[pz].list) {
    fail(file, "the PLY vertices have no x, y, z properties");
  }
  if (pindex < 0 || !face->properties[pindex].list) {
    fail(file, "the PLY faces have no 'vertex_indices' list");
  }
  if (ptag >= 0 && face->properties[ptag].list) fail(file, "the PLY face 'tag' is a list");

  // Vertex indices and triangle numbers are ints.
  constexpr long long max_count = std::numeric_limits<int>::max() / 3;
  if (vertex->count > max_count || face->count > max_count) {
    fail(file, "the PLY header declares more than " + std::to_string(max_count) +
                   " vertices or faces; split the mesh");
  }
  const long long nv = vertex->count;
  Builder b;
  // Binary PLY needs at least 3 bytes per vertex (3 x int8) and 4 per triangle.
  b.xyz.reserve(3 * plausible_count(nv, data.size(), 3));
  b.tri.reserve(3 * plausible_count(face->count, data.size(), 4));
  Text t(file, data, false);
  if (!binary) {
    // Move the text cursor to the body.
    while (!t.at_end() && t.word() != "end_header") t.next_line();
    t.next_line();
  }
  const char* p = data.data() + body;
  const char* const end = data.data() + data.size();
  std::vector<double> values;
  for (const PlyElement& e : elements) {
    // An element without properties takes no bytes, however many the header declares.
    if (e.properties.empty()) continue;
    const bool is_vertex = &e == vertex, is_face = &e == face;
    for (long long i = 0; i < e.count; ++i) {
      const auto where = [&] {
        return "it ends inside " + e.name + " " + std::to_string(i) + " of " +
               std::to_string(e.count);
      };
      // Reads one value; properties nobody uses are stepped over unparsed.
      enum Use { coordinate, integer, skip };
      auto next = [&](PlyType type, Use use) -> double {
        if (binary) {
          const size_t n = ply_size(type);
          if (static_cast<size_t>(end - p) < n) truncated(file, where());
          const double x = ply_value(type, p);
          p += n;
          if (use == coordinate && !std::isfinite(x)) {
            fail(file, e.name + " " + std::to_string(i) + " has a non-finite coordinate");
          }
          // A count, index or tag stored as float must be a whole number an int can hold.
          if (use == integer &&
              !(std::abs(x) <= std::numeric_limits<int>::max() && x == std::floor(x))) {
            fail(file, e.name + " " + std::to_string(i) +
                           " has a count, index or tag that is not a whole number within the range "
                           "of an int");
          }
          return x;
        }
        const std::string_view w = t.token();
        if (w.empty()) truncated(file, where());
        if (use == coordinate) return t.coordinate(w, "a coordinate");
        if (use == integer) {
          const long long n = t.integer(w, "an integer");
          if (n < std::numeric_limits<int>::min() || n > std::numeric_limits<int>::max()) {
            t.fail("integer " + std::to_string(n) + " is out of range");
          }
          return static_cast<double>(n);
        }
        return 0.0;
      };
      int tag = kNoFaceTag;
      double xyz[3] = {0, 0, 0};
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& prop = e.properties[k];
        const int slot = static_cast<int>(k);
        if (prop.list) {
          const double n = next(prop.count_type, integer);
          if (n < 0) fail(file, e.name + " " + std::to_string(i) + " has a negative list size");
          for (long long j = 0; j < static_cast<long long>(n); ++j) {
            const bool indices = is_face && slot == pindex;
            const double v = next(prop.type, indices ? integer : skip);
            if (indices) {
              if (v < 0 || v >= static_cast<double>(nv)) {
                fail(file, "face " + std::to_string(i) + " refers to vertex " +
                               std::to_string(static_cast<long long>(v)) +
                               ", out of range (the file has " + count_text(nv, "vertex") + ")");
              }
              b.polygon.push_back(static_cast<int>(v));
            }
          }
          continue;
        }
        const bool is_xyz = is_vertex && (slot == px || slot == py || slot == pz);
        const bool is_tag = is_face && slot == ptag;
        const double v = next(prop.type, is_xyz ? coordinate : is_tag ? integer : skip);
        if (is_vertex) {
          if (slot == px) xyz[0] = v;
          if (slot == py) xyz[1] = v;
          if (slot == pz) xyz[2] = v;
        }
        if (is_tag) tag = static_cast<int>(v);
      }
      if (is_vertex) b.vertex(xyz[0], xyz[1], xyz[2]);
      if (is_face) {
        if (b.polygon.size() < 3) {
          fail(file, "face " + std::to_string(i) + " has fewer than 3 vertices");
        }
        b.emit_polygon(tag);
      }
    }
  }
  return b.finish(file);
}

// ---------------------------------------------------------------------------------------
// Writing

// Formats numbers into a large buffer that is handed to the stream in big pieces.
class Out {
 public:
  explicit Out(std::ostream& out) : out_(out) { buffer_.reserve(kChunk + 256); }
  ~Out() = default;

  Out& operator<<(std::string_view s) {
    buffer_ += s;
    spill();
    return *this;
  }
  Out& operator<<(double x) { return number(x); }
  Out& operator<<(long long x) { return number(x); }
  Out& operator<<(int x) { return number(x); }
  template <class T>
  void raw(const T& x) {
    buffer_.append(reinterpret_cast<const char*>(&x), sizeof x);
    spill();
  }
  void finish() {
    out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
  }

 private:
  static constexpr size_t kChunk = size_t{1} << 20;
  template <class T>
  Out& number(T x) {
    char text[32];
    // Shortest form that reads back to the same value.
    const auto r = std::to_chars(text, text + sizeof text, x);
    buffer_.append(text, r.ptr);
    spill();
    return *this;
  }
  void spill() {
    if (buffer_.size() >= kChunk) finish();
  }
  std::ostream& out_;
  std::string buffer_;
};

bool has_tags(const TriMesh& m) {
  return m.face_tags.size() == m.F.rows() && (m.face_tags.array() != kNoFaceTag).any();
}

void write_obj(Out& o, const TriMesh& m) {
  o << "# blankflat mesh: " << m.vertex_count() << " vertices, " << m.triangle_count()
    << " triangles\n";
  for (int i = 0; i < m.vertex_count(); ++i) {
    o << "v " << m.V(i, 0) << " " << m.V(i, 1) << " " << m.V(i, 2) << "\n";
  }
  for (int t = 0; t < m.triangle_count(); ++t) {
    o << "f " << m.F(t, 0) + 1 << " " << m.F(t, 1) + 1 << " " << m.F(t, 2) + 1 << "\n";
  }
}

void write_off(Out& o, const TriMesh& m) {
  o << "OFF\n" << m.vertex_count() << " " << m.triangle_count() << " 0\n";
  for (int i = 0; i < m.vertex_count(); ++i) {
    o << m.V(i, 0) << " " << m.V(i, 1) << " " << m.V(i, 2) << "\n";
  }
  for (int t = 0; t < m.triangle_count(); ++t) {
    o << "3 " << m.F(t, 0) << " " << m.F(t, 1) << " " << m.F(t, 2) << "\n";
  }
}

Eigen::Vector3d unit_normal(const TriMesh& m, int t) {
  const Eigen::Vector3d a = m.V.row(m.F(t, 0)), b = m.V.row(m.F(t, 1)), c = m.V.row(m.F(t, 2));
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double len = n.norm();
  return len > 0.0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
}

void write_stl_ascii(Out& o, const TriMesh& m) {
  o << "solid blankflat\n";
  for (int t = 0; t < m.triangle_count(); ++t) {
    const Eigen::Vector3d n = unit_normal(m, t);
    o << "facet normal " << n.x() << " " << n.y() << " " << n.z() << "\nouter loop\n";
    for (int k = 0; k < 3; ++k) {
      const int v = m.F(t, k);
      o << "vertex " << m.V(v, 0) << " " << m.V(v, 1) << " " << m.V(v, 2) << "\n";
    }
    o << "endloop\nendfacet\n";
  }
  o << "endsolid blankflat\n";
}

void write_stl_binary(Out& o, const TriMesh& m) {
  // The header must not start with "solid", or readers may take it for ASCII.
  char header[80] = "binary STL written by blankflat";
  o << std::string_view(header, sizeof header);
  o.raw(static_cast<std::uint32_t>(m.triangle_count()));
  for (int t = 0; t < m.triangle_count(); ++t) {
    float c[12];
    const Eigen::Vector3d n = unit_normal(m, t);
    for (int d = 0; d < 3; ++d) c[d] = static_cast<float>(n[d]);
    for (int k = 0; k < 3; ++k) {
      for (int d = 0; d < 3; ++d) c[3 + 3 * k + d] = static_cast<float>(m.V(m.F(t, k), d));
    }
    o.raw(c);
    o.raw(std::uint16_t{0});
  }
}

void write_ply(Out& o, const TriMesh& m, bool binary) {
  const bool tags = has_tags(m);
  o << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\n"
    << "comment written by blankflat, units mm\n"
    << "element vertex " << m.vertex_count() << "\n"
    << "property double x\nproperty double y\nproperty double z\n"
    << "element face " << m.triangle_count() << "\n"
    << "property list uchar int vertex_indices\n"
    << (tags ? "property int tag\n" : "") << "end_header\n";
  for (int i = 0; i < m.vertex_count(); ++i) {
    if (binary) {
      for (int d = 0; d < 3; ++d) o.raw(m.V(i, d));
    } else {
      o << m.V(i, 0) << " " << m.V(i, 1) << " " << m.V(i, 2) << "\n";
    }
  }
  for (int t = 0; t < m.triangle_count(); ++t) {
    if (binary) {
      o.raw(std::uint8_t{3});
      for (int k = 0; k < 3; ++k) o.raw(static_cast<std::int32_t>(m.F(t, k)));
      if (tags) o.raw(static_cast<std::int32_t>(m.face_tags[t]));
    } else {
      o << "3 " << m.F(t, 0) << " " << m.F(t, 1) << " " << m.F(t, 2);
      if (tags) o << " " << m.face_tags[t];
      o << "\n";
    }
  }
}

}  // namespace

MeshFormat detect_mesh_format(const fs::path& path) {
  std::uintmax_t size = 0;
  const std::string head = read_bytes(path, 4096, &size);
  return format_of(path, head, size);
}

TriMesh read_mesh(const fs::path& path) {
  std::uintmax_t size = 0;
  return read_mesh_bytes(read_bytes(path, 0, &size), path);
}

TriMesh read_mesh_bytes(std::string_view data, const fs::path& path) {
  if (data.empty())
    throw Error("cannot read " + quoted(path) + ": the file is empty", ErrorCode::unreadable);
  switch (format_of(path, data, data.size())) {
    case MeshFormat::obj:
      return read_obj(path, data);
    case MeshFormat::off:
      return read_off(path, data);
    case MeshFormat::stl_ascii:
      return read_stl_ascii(path, data);
    case MeshFormat::stl_binary:
      return read_stl_binary(path, data);
    case MeshFormat::ply_ascii:
      return read_ply(path, data, false);
    case MeshFormat::ply_binary:
      return read_ply(path, data, true);
    case MeshFormat::automatic:
      break;
  }
  throw std::logic_error("format_of returned no format");
}

void write_mesh(const fs::path& path, const TriMesh& mesh, const WriteMeshOptions& options) {
  if (mesh.F.size() > 0 && (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= mesh.vertex_count())) {
    throw std::out_of_range("write_mesh: a triangle refers to a vertex outside V");
  }
  MeshFormat format = options.format;
  if (format == MeshFormat::automatic) {
    const std::string ext = lower_extension(path);
    if (ext == ".obj") {
      format = MeshFormat::obj;
    } else if (ext == ".off") {
      format = MeshFormat::off;
    } else if (ext == ".stl") {
      format = options.binary ? MeshFormat::stl_binary : MeshFormat::stl_ascii;
    } else if (ext == ".ply") {
      format = options.binary ? MeshFormat::ply_binary : MeshFormat::ply_ascii;
    } else {
      throw Error(
          quoted(path) + ": cannot write mesh format '" + ext + "'; use .obj, .off, .stl or .ply",
          ErrorCode::bad_option);
    }
  }
  const bool binary = format == MeshFormat::stl_binary || format == MeshFormat::ply_binary;
  write_file_atomically(
      path,
      [&](std::ostream& stream) {
        Out o(stream);
        switch (format) {
          case MeshFormat::obj:
            write_obj(o, mesh);
            break;
          case MeshFormat::off:
            write_off(o, mesh);
            break;
          case MeshFormat::stl_ascii:
            write_stl_ascii(o, mesh);
            break;
          case MeshFormat::stl_binary:
            write_stl_binary(o, mesh);
            break;
          case MeshFormat::ply_ascii:
            write_ply(o, mesh, false);
            break;
          case MeshFormat::ply_binary:
            write_ply(o, mesh, true);
            break;
          case MeshFormat::automatic:
            break;
        }
        o.finish();
      },
      binary);
}

}  // namespace blankflat
