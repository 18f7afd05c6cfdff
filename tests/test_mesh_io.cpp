#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "mesh/clean.hpp"
#include "mesh/io.hpp"
#include "mesh/topology.hpp"
#include "support.hpp"
#include "testing/mesh_shapes.hpp"

using namespace blankflat;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

// A grid with coordinates that have no short decimal form, so a writer that rounds shows.
TriMesh wavy_sheet() {
  TriMesh m = test::grid(5, 4);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  for (int v = 0; v < m.vertex_count(); ++v) {
    m.V(v, 0) = 10.0 * m.V(v, 0) + jitter(rng) / 3.0;
    m.V(v, 1) = 10.0 * m.V(v, 1) + jitter(rng) / 7.0;
    m.V(v, 2) = std::sin(m.V(v, 0) / 9.0) * 12.345678901234567;
  }
  for (int t = 0; t < m.triangle_count(); ++t) m.face_tags[t] = t % 3;
  return m;
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string read_error(const fs::path& p) {
  try {
    read_mesh(p);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

// Same triangles corner by corner, positions within `tol` (the soup an STL gives back has
// other vertex numbers).
void check_same_triangles(const TriMesh& a, const TriMesh& b, double tol) {
  REQUIRE(a.triangle_count() == b.triangle_count());
  double worst = 0.0;
  for (int t = 0; t < a.triangle_count(); ++t) {
    for (int k = 0; k < 3; ++k) {
      worst = std::max(worst, (a.V.row(a.F(t, k)) - b.V.row(b.F(t, k))).norm());
    }
  }
  CHECK(worst <= tol);
}

struct Case {
  const char* file;
  WriteMeshOptions options;
  MeshFormat format;
  bool exact_indices;  // vertices and triangles come back as written
};

}  // namespace

TEST_CASE("mesh io: every writer round-trips through its reader", "[io]") {
  const fs::path dir = test::scratch_dir("mesh-io-roundtrip");
  const TriMesh m = wavy_sheet();
  const Case cases[] = {
      {"a.obj", {}, MeshFormat::obj, true},
      {"a.off", {}, MeshFormat::off, true},
      {"a.ply", {}, MeshFormat::ply_binary, true},
      {"b.ply", {MeshFormat::automatic, false}, MeshFormat::ply_ascii, true},
      {"a.stl", {}, MeshFormat::stl_binary, false},
      {"b.stl", {MeshFormat::automatic, false}, MeshFormat::stl_ascii, false},
      {"c.STL", {MeshFormat::stl_ascii, true}, MeshFormat::stl_ascii, false},
  };
  for (const Case& c : cases) {
    SECTION(c.file) {
      const fs::path p = dir / c.file;
      write_mesh(p, m, c.options);
      CHECK(detect_mesh_format(p) == c.format);
      const TriMesh r = read_mesh(p);
      // Binary STL holds floats: about 1e-7 relative to coordinates of ~50 mm.
      const double tol = c.format == MeshFormat::stl_binary ? 1e-5 : 0.0;
      check_same_triangles(m, r, tol);
      if (c.exact_indices) {
        CHECK(r.V == m.V);
        CHECK(r.F == m.F);
      } else {
        CHECK(r.vertex_count() == 3 * m.triangle_count());
        // Welding the soup restores the sheet.
        const CleanResult w = clean_mesh(r);
        CHECK(w.mesh.vertex_count() == m.vertex_count());
        CHECK(w.report.welded_vertices == 3 * m.triangle_count() - m.vertex_count());
        CHECK(disk_test(w.mesh).is_disk);
      }
      const bool tags_kept =
          c.format == MeshFormat::ply_ascii || c.format == MeshFormat::ply_binary;
      if (tags_kept) {
        CHECK(r.face_tags == m.face_tags);
      } else {
        CHECK((r.face_tags.array() == kNoFaceTag).all());
      }
      CHECK(r.face_tags.size() == r.triangle_count());
    }
  }
}

TEST_CASE("mesh io: binary STL whose header starts with 'solid' is read as binary", "[io]") {
  const fs::path dir = test::scratch_dir("mesh-io-solid");
  const TriMesh m = wavy_sheet();
  const fs::path p = dir / "part.stl";
  write_mesh(p, m);
  std::string bytes = read_text(p);
  std::memcpy(bytes.data(), "solid part exported by some CAD", 31);
  write_text(p, bytes);
  CHECK(detect_mesh_format(p) == MeshFormat::stl_binary);
  check_same_triangles(m, read_mesh(p), 1e-5);
}

TEST_CASE("mesh io: polygons are split into triangles", "[io]") {
  const fs::path dir = test::scratch_dir("mesh-io-polygons");
  // A unit square and a pentagon sharing edge 1-2, in every format that allows polygons.
  write_text(dir / "p.obj",
             "# polygons\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0.5 0\nv 2 1.5 0\nv 1.5 2 0\n"
             "vt 0 0\nvn 0 0 1\ng sheet\nf 1/1/1 2/1/1 3/1/1 4/1/1\nf -6//1 -3 -2 -1 -5\n");
  write_text(dir / "p.off",
             "OFF\n# comment\n7 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0.5 0\n2 1.5 0\n1.5 2 0\n"
             "4 0 1 2 3\n5 1 4 5 6 2 255 0 0\n");
  write_text(dir / "p.ply",
             "ply\nformat ascii 1.0\ncomment x\nelement vertex 7\nproperty float x\n"
             "property float y\nproperty float z\nproperty uchar red\nelement face 2\n"
             "property list uchar int vertex_indices\nend_header\n0 0 0 1\n1 0 0 1\n1 1 0 1\n"
             "0 1 0 1\n2 0.5 0 1\n2 1.5 0 1\n1.5 2 0 1\n4 0 1 2 3\n5 1 4 5 6 2\n");
  for (const char* name : {"p.obj", "p.off", "p.ply"}) {
    INFO(name);
    const TriMesh m = read_mesh(dir / name);
    CHECK(m.vertex_count() == 7);
    REQUIRE(m.triangle_count() == 2 + 3);
    const TopologyReport r = analyze_topology(m);
    CHECK(r.disk.is_disk);  // fans keep the orientation and share the edge
    double area = 0.0;
    for (int t = 0; t < m.triangle_count(); ++t) {
      const Eigen::Vector3d a = m.V.row(m.F(t, 0)), b = m.V.row(m.F(t, 1)), c = m.V.row(m.F(t, 2));
      area += 0.5 * (b - a).cross(c - a).z();
    }
    // Square 1 plus the pentagon (shoelace of its corners).
    CHECK(area == Approx(1.0 + 1.375));
  }
}

TEST_CASE("mesh io: missing, empty and unknown files are refused by name", "[io][errors]") {
  const fs::path dir = test::scratch_dir("mesh-io-files");
  const fs::path missing = dir / "nothing.obj";
  CHECK_THAT(read_error(missing), Contains(missing.string()) && Contains("does not exist"));
  write_text(dir / "empty.stl", "");
  CHECK_THAT(read_error(dir / "empty.stl"), Contains("empty.stl") && Contains("is empty"));
  write_text(dir / "a.xyz", "1 2 3\n");
  CHECK_THAT(read_error(dir / "a.xyz"), Contains("a.xyz") && Contains("unknown mesh format"));
  CHECK_THAT(read_error(dir), Contains("folder"));
  write_text(dir / "bin.obj", std::string("v 1 2 3\n\0\0\x01", 11));
  CHECK_THAT(read_error(dir / "bin.obj"), Contains("binary data"));
  write_text(dir / "noply.ply", "solid x\n");
  CHECK_THAT(read_error(dir / "noply.ply"), Contains("not a PLY file"));
  write_text(dir / "be.ply", "ply\nformat binary_big_endian 1.0\nend_header\n");
  CHECK_THAT(read_error(dir / "be.ply"), Contains("big-endian"));
  write_text(dir / "verts.obj", "v 0 0 0\nv 1 0 0\n");
  CHECK_THAT(read_error(dir / "verts.obj"), Contains("no triangles"));
}

TEST_CASE("mesh io: malformed text gives the line", "[io][errors]") {
  const fs::path dir = test::scratch_dir("mesh-io-malformed");
  struct Bad {
    const char* name;
    const char* text;
    std::vector<std::string> expect;
  };
  const Bad bad[] = {
      {"coord.obj", "v 0 0 0\nv 1 0 0\nv 1 x 0\n", {"line 3", "found 'x'"}},
      {"short.obj", "v 0 0 0\nv 1 0\n", {"line 2", "3 coordinates", "end of the line"}},
      {"nan.obj", "v 0 0 0\n# c\nv nan 0 0\n", {"line 3", "non-finite coordinate 'nan'"}},
      {"inf.off", "OFF\n3 1 0\n0 0 0\n1 0 inf\n0 1 0\n3 0 1 2\n", {"line 4", "non-finite"}},
      {"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", {"line 4", "index 4 is out of range"}},
      {"zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", {"line 4", "start at 1"}},
      {"neg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", {"line 4", "out of range"}},
      {"two.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", {"line 3", "at least 3"}},
      {"corner.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3x\n", {"line 4", "found '3x'"}},
      {"head.off", "NOT\n3 1 0\n", {"line 1", "does not start with 'OFF'"}},
      {"range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", {"line 6", "out of range"}},
      {"count.off", "OFF\n3 x 0\n", {"line 2", "face count"}},
      {"key.stl", "solid a\nfacet normal 0 0 1\nouter lop\n", {"line 3", "expected 'loop'"}},
      {"coord.stl",
       "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 z\n",
       {"line 6", "found 'z'"}},
      {"type.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\n",
       {"line 4", "unknown property type 'quad'"}},
      {"range.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
       "0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n",
       {"face 0 refers to vertex 5", "out of range"}},
      {"nan.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
       "0 0 0\n1 0 0\n0 -inf 0\n3 0 1 2\n",
       {"line 12", "non-finite"}},
      {"noxyz.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nelement face 0\n"
       "property list uchar int vertex_indices\nend_header\n0\n",
       {"no x, y, z"}},
  };
  for (const Bad& b : bad) {
    INFO(b.name);
    write_text(dir / b.name, b.text);
    const std::string message = read_error(dir / b.name);
    CHECK_THAT(message, Contains((dir / b.name).string()));
    for (const std::string& e : b.expect) CHECK_THAT(message, Contains(e));
  }
}

TEST_CASE("mesh io: truncated files are reported as truncated", "[io][errors]") {
  const fs::path dir = test::scratch_dir("mesh-io-truncated");
  const TriMesh m = wavy_sheet();
  for (const char* name : {"t.stl", "t.ply", "t.off"}) {
    write_mesh(dir / name, m);
  }
  auto cut = [&](const char* name, size_t drop) {
    const std::string bytes = read_text(dir / name);
    write_text(dir / name, bytes.substr(0, bytes.size() - drop));
    return read_error(dir / name);
  };
  CHECK_THAT(cut("t.stl", 10), Contains("truncated") && Contains("declares 40 triangles"));
  CHECK_THAT(cut("t.ply", 7), Contains("truncated") && Contains("face 39 of 40"));
  // Cut at the end of a line, and in the middle of one.
  const std::string off = read_text(dir / "t.off");
  const size_t last_lines = off.rfind('\n', off.rfind('\n', off.size() - 2) - 1) + 1;
  write_text(dir / "t.off", off.substr(0, last_lines));
  CHECK_THAT(read_error(dir / "t.off"), Contains("truncated") &&
                                            Contains("declares 30 vertices and 40 faces") &&
                                            Contains("ends after 38 faces"));
  write_text(dir / "t.off", off.substr(0, off.size() - 3));
  CHECK_THAT(read_error(dir / "t.off"), Contains("truncated") && Contains("middle of line 72"));
  write_text(dir / "head.stl", std::string(50, 'x'));
  CHECK_THAT(read_error(dir / "head.stl"), Contains("truncated") && Contains("84 bytes"));
  write_text(dir / "a.stl", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n");
  CHECK_THAT(read_error(dir / "a.stl"), Contains("truncated"));
  write_text(dir / "b.stl",
             "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
             "endloop\nendfacet\n");
  CHECK_THAT(read_error(dir / "b.stl"), Contains("truncated") && Contains("endsolid"));
  write_text(dir / "h.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
  CHECK_THAT(read_error(dir / "h.ply"), Contains("truncated") && Contains("end_header"));
}

TEST_CASE("mesh io: non-finite values in binary files are refused", "[io][errors]") {
  const fs::path dir = test::scratch_dir("mesh-io-binary-nan");
  const TriMesh m = wavy_sheet();
  write_mesh(dir / "n.stl", m);
  std::string stl = read_text(dir / "n.stl");
  const float inf = INFINITY;
  std::memcpy(stl.data() + 84 + 50 * 3 + 12 + 4, &inf, 4);  // triangle 3, first corner's y
  write_text(dir / "n.stl", stl);
  CHECK_THAT(read_error(dir / "n.stl"), Contains("triangle 3 has a non-finite coordinate"));

  write_mesh(dir / "n.ply", m);
  std::string ply = read_text(dir / "n.ply");
  const double nan = NAN;
  std::memcpy(ply.data() + ply.find("end_header\n") + 11 + 24 * 2 + 16, &nan, 8);  // vertex 2 z
  write_text(dir / "n.ply", ply);
  CHECK_THAT(read_error(dir / "n.ply"), Contains("vertex 2 has a non-finite coordinate"));
}

TEST_CASE("mesh io: OBJ and PLY carry a flat position per vertex, OFF and STL refuse one", "[io]") {
  const fs::path dir = test::scratch_dir("mesh-io-uv");
  const TriMesh m = wavy_sheet();
  VertexUV uv(m.vertex_count(), 2);
  for (int v = 0; v < m.vertex_count(); ++v) uv.row(v) << m.V(v, 0) / 3.0, -m.V(v, 1) / 7.0;

  write_mesh(dir / "a.obj", m, uv);
  std::ifstream obj(dir / "a.obj");
  int vt = 0, faces = 0;
  for (std::string line; std::getline(obj, line);) {
    std::istringstream s(line);
    std::string kind;
    s >> kind;
    if (kind == "vt") {
      double u = 0.0, w = 0.0;
      s >> u >> w;
      CHECK(u == uv(vt, 0));  // written in the shortest form that reads back exactly
      CHECK(w == uv(vt, 1));
      ++vt;
    } else if (kind == "f") {
      std::string corner;
      for (int k = 0; k < 3; ++k) {
        s >> corner;
        const std::string index = std::to_string(m.F(faces, k) + 1);
        CHECK(corner == index + "/" + index);
      }
      ++faces;
    }
  }
  CHECK(vt == m.vertex_count());
  CHECK(faces == m.triangle_count());

  // The readers skip the u and v properties and give back the mesh.
  for (const bool binary : {false, true}) {
    const fs::path p = dir / (binary ? "b.ply" : "a.ply");
    write_mesh(p, m, uv, {.binary = binary});
    const TriMesh back = read_mesh(p);
    CHECK(back.V == m.V);
    CHECK(back.F == m.F);
    CHECK(back.face_tags == m.face_tags);
  }
  CHECK(read_mesh(dir / "a.obj").V == m.V);

  CHECK_THROWS_WITH(write_mesh(dir / "a.stl", m, uv), Contains(".obj or .ply"));
  CHECK_THROWS_WITH(write_mesh(dir / "a.off", m, uv), Contains(".obj or .ply"));
  CHECK_THROWS_AS(write_mesh(dir / "c.obj", m, VertexUV(3, 2)), Error);
  CHECK_FALSE(fs::exists(dir / "a.stl"));
}

TEST_CASE("mesh io: writing refuses unknown formats and unwritable places", "[io][errors]") {
  const fs::path dir = test::scratch_dir("mesh-io-write");
  const TriMesh m = wavy_sheet();
  CHECK_THROWS_WITH(write_mesh(dir / "a.dxf", m), Contains("a.dxf") && Contains(".obj"));
  CHECK_THROWS_WITH(write_mesh(dir / "no" / "such" / "a.obj", m), Contains("cannot write"));
  // A folder in the way of the final name: the rename fails and no temporary is left over.
  fs::create_directory(dir / "taken.obj");
  fs::create_directory(dir / "taken.obj" / "inside");
  CHECK_THROWS_AS(write_mesh(dir / "taken.obj", m), Error);
  CHECK_THROWS_WITH(write_mesh(dir / "taken.obj", m), Contains("taken.obj"));
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  CHECK(files == 1);
  TriMesh bad = m;
  bad.F(0, 0) = 999;
  CHECK_THROWS_AS(write_mesh(dir / "bad.obj", bad), std::out_of_range);
}

TEST_CASE("atomic file: a failing writer leaves the old content", "[io]") {
  const fs::path dir = test::scratch_dir("mesh-atomic");
  const fs::path p = dir / "out.txt";
  write_file_atomically(p, [](std::ostream& o) { o << "old"; });
  CHECK_THROWS_AS(write_file_atomically(p,
                                        [](std::ostream& o) {
                                          o << "half";
                                          throw Error("stop");
                                        }),
                  Error);
  CHECK(read_text(p) == "old");
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  CHECK(files == 1);
}
