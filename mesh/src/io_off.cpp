#include "io_format.hpp"

namespace blankflat::mesh_io {

namespace fs = std::filesystem;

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

void write_off(Out& o, const TriMesh& m) {
  o << "OFF\n" << m.vertex_count() << " " << m.triangle_count() << " 0\n";
  for (int i = 0; i < m.vertex_count(); ++i) {
    o << m.V(i, 0) << " " << m.V(i, 1) << " " << m.V(i, 2) << "\n";
  }
  for (int t = 0; t < m.triangle_count(); ++t) {
    o << "3 " << m.F(t, 0) << " " << m.F(t, 1) << " " << m.F(t, 2) << "\n";
  }
}

}  // namespace blankflat::mesh_io
