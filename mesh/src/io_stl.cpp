#include <Eigen/Geometry>
#include <cstdint>

#include "io_format.hpp"

namespace blankflat::mesh_io {

namespace fs = std::filesystem;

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
      if (!is_finite(x)) {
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

namespace {

Eigen::Vector3d unit_normal(const TriMesh& m, int t) {
  const Eigen::Vector3d a = m.V.row(m.F(t, 0)), b = m.V.row(m.F(t, 1)), c = m.V.row(m.F(t, 2));
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double len = n.norm();
  return len > 0.0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
}

}  // namespace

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

}  // namespace blankflat::mesh_io
