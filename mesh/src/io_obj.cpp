#include "io_format.hpp"

namespace blankflat::mesh_io {

namespace fs = std::filesystem;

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

void write_obj(Out& o, const TriMesh& m, const VertexUV* uv) {
  o << "# blankflat mesh: " << m.vertex_count() << " vertices, " << m.triangle_count()
    << " triangles" << (uv != nullptr ? "; vt = flat position, mm" : "") << "\n";
  for (int i = 0; i < m.vertex_count(); ++i) {
    o << "v " << m.V(i, 0) << " " << m.V(i, 1) << " " << m.V(i, 2) << "\n";
  }
  if (uv != nullptr) {
    for (int i = 0; i < m.vertex_count(); ++i)
      o << "vt " << (*uv)(i, 0) << " " << (*uv)(i, 1) << "\n";
  }
  for (int t = 0; t < m.triangle_count(); ++t) {
    o << "f";
    for (int k = 0; k < 3; ++k) {
      o << " " << m.F(t, k) + 1;
      if (uv != nullptr) o << "/" << m.F(t, k) + 1;
    }
    o << "\n";
  }
}

}  // namespace blankflat::mesh_io
