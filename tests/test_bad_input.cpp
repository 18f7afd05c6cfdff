// Bad input, written by the tests themselves, and the tricky real files (kind f of
// ../shared/data/cad/SOURCES.md): each must give its specific error or its valid result, never
// a crash, a hang or a wrong blank. The command line must turn every error into exit code 1
// and one line on stderr, and write nothing.

#include <fenv.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cad/describe.hpp"
#include "cad/load_sheet.hpp"
#include "core/error.hpp"
#include "export/blanks.hpp"
#include "flatten/flatten.hpp"
#include "mesh/clean.hpp"
#include "mesh/io.hpp"
#include "mesh/topology.hpp"
#include "sheet/sheet.hpp"
#include "support.hpp"
#include "testing/fuzz_input.hpp"

using namespace blankflat;
using blankflat::test::quoted;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  REQUIRE(out);
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// A seed of a fuzz target: fuzz/corpus/<target>/<name>.
fs::path corpus_file(const std::string& target, const std::string& name) {
  return test::samples_dir().parent_path() / "fuzz/corpus" / target / name;
}

std::string read_error(const fs::path& path) {
  try {
    read_mesh(path);
  } catch (const Error& e) {
    return e.what();
  }
  FAIL("read_mesh accepted " << path);
  return {};
}

/// Division by zero, invalid operations and overflow trap while flatten() runs on bad input.
struct TrapFloatingPoint {
  TrapFloatingPoint() {
    feclearexcept(FE_ALL_EXCEPT);
    feenableexcept(FE_DIVBYZERO | FE_INVALID | FE_OVERFLOW);
  }
  ~TrapFloatingPoint() {
    fedisableexcept(FE_DIVBYZERO | FE_INVALID | FE_OVERFLOW);
    feclearexcept(FE_ALL_EXCEPT);
  }
};

std::string flatten_error(const TriMesh& mesh) {
  try {
    const TrapFloatingPoint traps;
    flatten(mesh);
  } catch (const Error& e) {
    return e.what();
  }
  FAIL("flatten accepted the mesh");
  return {};
}

TriMesh mesh_of(const std::vector<Eigen::Vector3d>& points,
                const std::vector<Eigen::Vector3i>& triangles) {
  TriMesh m;
  m.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i) m.V.row(static_cast<Eigen::Index>(i)) = points[i];
  m.F.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t i = 0; i < triangles.size(); ++i)
    m.F.row(static_cast<Eigen::Index>(i)) = triangles[i];
  m.face_tags = Eigen::VectorXi::Constant(m.F.rows(), kNoFaceTag);
  return m;
}

/// A 10 x 10 mm square of two triangles, offset by `at`.
TriMesh square(const Eigen::Vector3d& at = Eigen::Vector3d::Zero()) {
  return mesh_of({at, at + Eigen::Vector3d(10, 0, 0), at + Eigen::Vector3d(10, 10, 0),
                  at + Eigen::Vector3d(0, 10, 0)},
                 {{0, 1, 2}, {0, 2, 3}});
}

std::string noise(size_t n, unsigned seed) {
  std::mt19937 random(seed);
  std::string bytes(n, '\0');
  for (char& c : bytes) c = static_cast<char>(random() & 0xff);
  return bytes;
}

bool folder_is_empty(const fs::path& dir) { return !fs::exists(dir) || fs::is_empty(dir); }

/// Runs `blankflat ARGS` and returns its exit code; `err` gets what it wrote to stderr.
int run_blankflat(const std::string& args, std::string* err) {
  return test::run("{ " + quoted(test::blankflat_exe()) + " " + args + " >/dev/null; }", err);
}

/// `blankflat flatten INPUT -o OUT [extra]` must fail: exit 1, one line on stderr that names the
/// file and says `what`, and nothing in OUT.
void expect_cli_failure(const fs::path& input, const fs::path& out, const std::string& what,
                        const std::string& extra = "") {
  std::string err;
  const int code =
      run_blankflat("flatten " + quoted(input) + " -o " + quoted(out) + " " + extra, &err);
  INFO("blankflat flatten " << input << " said: " << err);
  CHECK(code == 1);
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  CHECK_THAT(err, Contains(input.filename().string()) && Contains(what));
  CHECK(folder_is_empty(out));
}

/// `blankflat flatten INPUT -o OUT` must succeed and write the DXF, SVG and JSON report;
/// returns the report.
nlohmann::json expect_cli_blank(const fs::path& input, const fs::path& out) {
  std::string err;
  const int code = run_blankflat("flatten " + quoted(input) + " -o " + quoted(out), &err);
  INFO("blankflat flatten " << input << " said: " << err);
  REQUIRE(code == 0);
  const std::string stem = input.stem().string();
  for (const char* suffix : {".dxf", ".svg", ".json"})
    CHECK(fs::is_regular_file(out / (stem + suffix)));
  const nlohmann::json report = nlohmann::json::parse(read_bytes(out / (stem + ".json")));
  CHECK(report["distortion"]["flipped_triangles"] == 0);
  return report;
}

const std::vector<const char*> kMeshExtensions = {".obj", ".off", ".stl", ".ply"};

/// The options and the sheet that fuzz_contours makes of the bytes in `file`.
std::pair<ContourOptions, TriMesh> contour_case(const fs::path& file) {
  const std::string bytes = read_bytes(file);
  fuzz::Bytes in(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  ContourOptions options;
  const double tolerances[] = {0.01, 0.001, 0.1, 1.0};
  options.tolerance = tolerances[in.below(4)];
  options.fit_arcs = in.bit();
  options.fit_circles = in.bit();
  options.face_lines = in.bit();
  const bool lift = in.bit();
  return {options, fuzz::grid_sheet(in, lift)};
}

}  // namespace

TEST_CASE("bad input: empty files", "[bad_input]") {
  const fs::path dir = test::scratch_dir("bad-empty");
  for (const char* ext : kMeshExtensions) {
    const fs::path file = dir / (std::string("empty") + ext);
    write_bytes(file, "");
    CHECK_THAT(read_error(file),
               Contains("empty" + std::string(ext)) && Contains("the file is empty"));
    CHECK_THROWS_WITH(read_mesh_bytes("", file), Contains("the file is empty"));
  }
  write_bytes(dir / "empty.step", "");
  CHECK_THROWS_WITH(load_sheet(dir / "empty.step"), Contains("empty.step") && Contains("empty"));
  expect_cli_failure(dir / "empty.stl", dir / "out", "the file is empty");
  expect_cli_failure(dir / "empty.step", dir / "out", "the file is empty");
}

TEST_CASE("bad input: truncated files", "[bad_input]") {
  const fs::path dir = test::scratch_dir("bad-truncated");
  const TriMesh m = square();
  for (const char* name : {"t.stl", "t.ply"}) {
    write_mesh(dir / name, m);  // binary
    const std::string whole = read_bytes(dir / name);
    write_bytes(dir / name, whole.substr(0, whole.size() - 7));
    CHECK_THAT(read_error(dir / name), Contains("truncated"));
  }
  write_mesh(dir / "t.off", m);
  const std::string off = read_bytes(dir / "t.off");
  write_bytes(dir / "t.off", off.substr(0, off.find("3 0 2 3")));
  CHECK_THAT(read_error(dir / "t.off"), Contains("truncated") &&
                                            Contains("declares 4 vertices and 2 faces") &&
                                            Contains("after 1 face"));
  write_mesh(dir / "t.stl", m, {MeshFormat::stl_ascii});
  const std::string stl = read_bytes(dir / "t.stl");
  write_bytes(dir / "t.stl", stl.substr(0, stl.find("endsolid")));
  CHECK_THAT(read_error(dir / "t.stl"), Contains("truncated") && Contains("endsolid"));
  expect_cli_failure(dir / "t.stl", dir / "out", "truncated");

  // A STEP file cut in half refers to instances it no longer defines.
  write_bytes(dir / "half.step", R"(ISO-10303-21;
HEADER;
FILE_DESCRIPTION((''),'2;1');
FILE_NAME('half.step','2026-01-01T00:00:00',(''),(''),'','','');
FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));
ENDSEC;
DATA;
#1=ADVANCED_FACE('',(#2),#3,.T.);
#2=FACE_OUTER_BOUND('',#4,.T.);
)");
  CHECK_THROWS_WITH(load_sheet(dir / "half.step"),
                    Contains("half.step") && Contains("does not define"));
  expect_cli_failure(dir / "half.step", dir / "out", "does not define");
}

TEST_CASE("bad input: headers that declare more than the file holds", "[bad_input]") {
  const fs::path dir = test::scratch_dir("bad-headers");
  // Counts near the int limit in a tiny file: refused as truncated without reserving gigabytes.
  write_bytes(dir / "many.off", "OFF\n2147483647 2147483647 0\n0 0 0\n");
  CHECK_THAT(read_error(dir / "many.off"),
             Contains("truncated") && Contains("declares 2147483647 vertices"));
  const std::string ply_head = "ply\nformat binary_little_endian 1.0\n";
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  write_bytes(dir / "many.ply",
              ply_head + "element vertex 700000000\n" + xyz +
                  "element face 700000000\nproperty list uchar int vertex_indices\nend_header\n" +
                  std::string(12, '\0'));
  CHECK_THAT(read_error(dir / "many.ply"),
             Contains("truncated") && Contains("vertex 1 of 700000000"));
  write_bytes(dir / "huge.ply",
              ply_head + "element vertex 3000000000\n" + xyz +
                  "element face 1\nproperty list uchar int vertex_indices\nend_header\n");
  CHECK_THAT(read_error(dir / "huge.ply"), Contains("declares more than"));
  // An element without properties takes no bytes however many there are: skipped at once.
  const std::string triangle =
      std::string(36, '\0') + "\x03" + std::string("\0\0\0\0\x01\0\0\0\x02\0\0\0", 12);
  std::string empty_element =
      ply_head + "element vertex 3\n" + xyz + "element nothing 1000000000000000\n" +
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n" + triangle;
  std::memcpy(empty_element.data() + empty_element.size() - 49 + 12, "\0\0\x80\x3f",
              4);  // vertex 1: x = 1
  std::memcpy(empty_element.data() + empty_element.size() - 49 + 28, "\0\0\x80\x3f",
              4);  // vertex 2: y = 1
  write_bytes(dir / "empty-element.ply", empty_element);
  const TriMesh one = read_mesh(dir / "empty-element.ply");
  CHECK(one.triangle_count() == 1);
  CHECK(one.V(1, 0) == 1.0f);
  CHECK(one.V(2, 1) == 1.0f);
  // A list count stored as a float must be a whole number an int holds, not 1e30 or NaN.
  std::string float_count = ply_head + "element vertex 3\n" + xyz +
                            "element face 1\nproperty list float int vertex_indices\nend_header\n" +
                            std::string(36, '\0');
  for (const float count : {1e30f, NAN, 2.5f}) {
    std::string bytes = float_count + std::string(4, '\0') + std::string(12, '\0');
    std::memcpy(bytes.data() + float_count.size(), &count, 4);
    write_bytes(dir / "float-count.ply", bytes);
    CHECK_THAT(read_error(dir / "float-count.ply"), Contains("not a whole number"));
  }
}

TEST_CASE("bad input: binary noise", "[bad_input]") {
  const fs::path dir = test::scratch_dir("bad-noise");
  const std::string bytes = noise(4096, 17);
  for (const char* ext : kMeshExtensions) write_bytes(dir / (std::string("noise") + ext), bytes);
  CHECK_THAT(read_error(dir / "noise.obj"), Contains("binary data, not obj text"));
  CHECK_THAT(read_error(dir / "noise.off"), Contains("binary data, not off text"));
  CHECK_THAT(read_error(dir / "noise.ply"), Contains("not a PLY file"));
  // Random bytes as a binary STL: the header's triangle count is far more than the file holds.
  CHECK_THAT(read_error(dir / "noise.stl"), Contains("truncated") && Contains("4096 bytes"));
  write_bytes(dir / "noise.step", bytes);
  write_bytes(dir / "noise.igs", bytes);
  for (const char* name : {"noise.step", "noise.igs"}) {
    CHECK_THROWS_WITH(load_sheet(dir / name),
                      Contains(name) && Contains("not a STEP or IGES file"));
    CHECK_THROWS_WITH(describe(dir / name), Contains("not a STEP or IGES file"));
  }
  expect_cli_failure(dir / "noise.ply", dir / "out", "not a PLY file");
  expect_cli_failure(dir / "noise.igs", dir / "out", "not a STEP or IGES file");
}

TEST_CASE("bad input: files under the wrong extension", "[bad_input]") {
  const fs::path dir = test::scratch_dir("bad-extension");
  TriMesh m = square();
  // A text mesh long enough to be mistaken for a binary STL header.
  for (int i = 0; i < 3; ++i) m.V.row(i) += Eigen::RowVector3d(0.123456789, 0.987654321, 0.5);
  write_mesh(dir / "part.obj", m);
  fs::copy_file(dir / "part.obj", dir / "obj-as.stl");
  fs::copy_file(dir / "part.obj", dir / "obj-as.ply");
  fs::copy_file(dir / "part.obj", dir / "obj-as.step");
  fs::copy_file(dir / "part.obj", dir / "obj-as.txt");
  write_mesh(dir / "part.stl", m);
  fs::copy_file(dir / "part.stl", dir / "stl-as.obj");
  CHECK_THAT(read_error(dir / "obj-as.stl"), Contains("not an STL file") && Contains("extension"));
  CHECK_THAT(read_error(dir / "obj-as.ply"), Contains("not a PLY file"));
  CHECK_THAT(read_error(dir / "stl-as.obj"), Contains("binary data"));
  CHECK_THAT(read_error(dir / "obj-as.txt"), Contains("unknown mesh format '.txt'"));
  CHECK_THROWS_WITH(load_sheet(dir / "obj-as.step"), Contains("not a STEP or IGES file"));
  // The same content under the right name is the square, from the file or from memory.
  const TriMesh from_file = read_mesh(dir / "part.obj");
  CHECK(from_file.V == m.V);
  CHECK(from_file.F == m.F);
  const TriMesh soup = read_mesh_bytes(read_bytes(dir / "stl-as.obj"), "part.stl");
  CHECK(soup.triangle_count() == 2);
  CHECK(soup.V.row(5).cast<float>() == m.V.row(3).cast<float>());  // corner 3 of triangle 1
  CHECK_THROWS_WITH(read_mesh_bytes(read_bytes(dir / "part.obj"), "memory.stl"),
                    Contains("'memory.stl'"));
  expect_cli_failure(dir / "obj-as.stl", dir / "out", "not an STL file");
  expect_cli_failure(dir / "obj-as.step", dir / "out", "not a STEP or IGES file");
}

TEST_CASE("bad input: huge coordinates", "[bad_input]") {
  const fs::path dir = test::scratch_dir("bad-huge");
  write_bytes(dir / "over.obj", "v 0 0 0\nv 1 0 0\nv 0 1e309 0\nf 1 2 3\n");
  CHECK_THAT(read_error(dir / "over.obj"),
             Contains("line 3") && Contains("out of the range of a double"));

  // Representable but absurd: the weld grid cannot number its cells; flatten() overflows its
  // squared lengths unless it refuses first.
  write_mesh(dir / "huge.obj",
             mesh_of({{1e300, 0, 0}, {1e300, 1e299, 0}, {-1e300, 0, 1e300}}, {{0, 1, 2}}));
  CHECK(read_mesh(dir / "huge.obj").V(0, 0) == 1e300);
  CHECK_THROWS_WITH(clean_mesh(read_mesh(dir / "huge.obj")),
                    Contains("too small for coordinates this large"));
  CHECK_THAT(
      flatten_error(mesh_of({{1e300, 0, 0}, {1e300, 1e299, 0}, {-1e300, 0, 1e300}}, {{0, 1, 2}})),
      Contains("flatten:"));
  expect_cli_failure(dir / "huge.obj", dir / "out", "too small for coordinates this large");

  // Far from the origin but sane (10 km away, a 10 mm square): the blank is still the square.
  write_mesh(dir / "far.obj", square(Eigen::Vector3d(1e7, -1e7, 5e6)));
  const nlohmann::json report = expect_cli_blank(dir / "far.obj", dir / "far");
  CHECK(report["blank"]["area_mm2"].get<double>() == Approx(100.0).epsilon(1e-6));
  CHECK(report["blank"]["perimeter_mm"].get<double>() == Approx(40.0).epsilon(1e-6));
}

TEST_CASE("bad input: NaN and infinity", "[bad_input]") {
  const fs::path dir = test::scratch_dir("bad-nan");
  write_bytes(dir / "nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n");
  CHECK_THAT(read_error(dir / "nan.obj"),
             Contains("line 3") && Contains("non-finite coordinate 'nan'"));
  write_bytes(dir / "inf.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 -inf 0\n3 0 1 2\n");
  CHECK_THAT(read_error(dir / "inf.off"),
             Contains("line 5") && Contains("non-finite coordinate '-inf'"));
  write_bytes(dir / "nan.ply",
              "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float "
              "y\nproperty float z\n"
              "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 NaN "
              "0\n0 1 0\n3 0 1 2\n");
  CHECK_THAT(read_error(dir / "nan.ply"), Contains("non-finite coordinate"));
  write_mesh(dir / "nan.stl", square());
  std::string stl = read_bytes(dir / "nan.stl");
  const float nan = NAN;
  std::memcpy(stl.data() + 84 + 50 + 12 + 8, &nan, 4);  // triangle 1, first corner's z
  write_bytes(dir / "nan.stl", stl);
  CHECK_THAT(read_error(dir / "nan.stl"), Contains("triangle 1 has a non-finite coordinate"));
  expect_cli_failure(dir / "nan.stl", dir / "out", "non-finite");

  TriMesh m = square();
  m.V(2, 1) = NAN;
  CHECK_THAT(flatten_error(m), Contains("non-finite"));
  CHECK_THROWS_WITH(clean_mesh(m), Contains("vertex 2 has a non-finite coordinate"));
}

TEST_CASE("bad input: zero-area triangles", "[bad_input]") {
  const fs::path dir = test::scratch_dir("bad-zero-area");
  // The square plus a sliver on its bottom edge (three collinear corners).
  TriMesh m = mesh_of({{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}, {5, 0, 0}},
                      {{0, 1, 2}, {0, 2, 3}, {0, 4, 1}});
  const CleanResult cleaned = clean_mesh(m);
  CHECK(cleaned.report.zero_area_triangles == 1);
  CHECK(cleaned.mesh.triangle_count() == 2);
  CHECK(disk_test(cleaned.mesh).is_disk);
  CHECK_THAT(flatten_error(m), Contains("triangle 2 is degenerate"));
  // Through the command line the sliver is cleaned away and the square is the blank.
  write_mesh(dir / "sliver.obj", m);
  const nlohmann::json report = expect_cli_blank(dir / "sliver.obj", dir / "sliver");
  CHECK(report["blank"]["area_mm2"].get<double>() == Approx(100.0));

  // Nothing but slivers: no triangle is left to flatten.
  write_mesh(dir / "slivers.obj",
             mesh_of({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}}, {{0, 1, 2}, {1, 2, 3}}));
  expect_cli_failure(dir / "slivers.obj", dir / "out", "no triangles");
}

TEST_CASE("bad input: non-manifold fans", "[bad_input]") {
  const fs::path dir = test::scratch_dir("bad-non-manifold");
  // A fin: three right triangles (legs 10 mm) on the edge 0-1.
  const TriMesh fin = mesh_of({{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, -10, 0}, {0, 0, 10}},
                              {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  const std::vector<NonManifoldEdge> edges = non_manifold_edges(fin);
  REQUIRE(edges.size() == 1);
  CHECK(edges[0].a == 0);
  CHECK(edges[0].b == 1);
  CHECK(edges[0].triangles == std::vector<int>{0, 1, 2});
  CHECK(disk_test(fin).defect == DiskDefect::non_manifold);
  // A bowtie: two triangles that touch at vertex 0 only.
  const TriMesh bowtie = mesh_of({{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {-10, 0, 0}, {-10, -10, 0}},
                                 {{0, 1, 2}, {0, 3, 4}});
  CHECK(non_manifold_vertices(bowtie) == std::vector<int>{0});
  SheetReport sheet_report;
  CHECK(prepare_sheets(bowtie, {}, &sheet_report).size() == 2);
  CHECK(flatten_error(bowtie) ==
        "flatten: the mesh has 2 separate pieces; flatten each piece on its own");

  // The command line splits both into their flaps: every flap is its own exact blank.
  write_mesh(dir / "fin.obj", fin);
  nlohmann::json report = expect_cli_blank(dir / "fin.obj", dir / "fin");
  CHECK(report["blank"]["outer_contours"] == 3);
  CHECK(report["blank"]["area_mm2"].get<double>() == Approx(150.0));
  write_mesh(dir / "bowtie.obj", bowtie);
  report = expect_cli_blank(dir / "bowtie.obj", dir / "bowtie");
  CHECK(report["blank"]["outer_contours"] == 2);
  CHECK(report["blank"]["area_mm2"].get<double>() == Approx(100.0));
}

TEST_CASE("bad input: a million duplicate vertices", "[bad_input]") {
  const fs::path dir = test::scratch_dir("bad-soup");
  // A 500 x 334 grid of 1 mm squares written as binary STL: 334000 triangles that each repeat
  // their corners, 1002000 vertices in all, which welding must bring back to 501 x 335.
  const int nx = 500, ny = 334;
  TriMesh grid;
  grid.V.resize((nx + 1) * (ny + 1), 3);
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) grid.V.row(j * (nx + 1) + i) << i, j, 0.0;
  }
  grid.F.resize(2 * nx * ny, 3);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, t = 2 * (j * nx + i);
      grid.F.row(t) << a, a + 1, a + nx + 2;
      grid.F.row(t + 1) << a, a + nx + 2, a + nx + 1;
    }
  }
  write_mesh(dir / "soup.stl", grid);
  const TriMesh soup = read_mesh(dir / "soup.stl");
  REQUIRE(soup.vertex_count() == 1'002'000);
  const CleanResult cleaned = clean_mesh(soup);
  CHECK(cleaned.mesh.vertex_count() == (nx + 1) * (ny + 1));
  CHECK(cleaned.mesh.triangle_count() == 2 * nx * ny);
  CHECK(cleaned.report.welded_vertices == 1'002'000 - (nx + 1) * (ny + 1));
  CHECK(cleaned.report.removed_triangles() == 0);
  const TopologyReport topology = analyze_topology(cleaned.mesh);
  CHECK(topology.disk.is_disk);
  REQUIRE(topology.boundary_loop_lengths.size() == 1);
  CHECK(topology.boundary_loop_lengths[0] == Approx(2.0 * (nx + ny)));

  // Every corner at one point: all triangles collapse and nothing is left.
  TriMesh point = soup;
  point.V.setConstant(3.25);
  const CleanResult collapsed = clean_mesh(point);
  CHECK(collapsed.report.welded_vertices == 1'002'000 - 1);
  CHECK(collapsed.report.repeated_index_triangles == 2 * nx * ny);
  CHECK(collapsed.mesh.triangle_count() == 0);

  // The command line refuses the part before the solve when it is over its triangle budget.
  expect_cli_failure(dir / "soup.stl", dir / "out", "more than --max-triangles 100000",
                     "--max-triangles 100000");
}

// ---------------------------------------------------------------------------------------------
// The tricky real files (kind f).

TEST_CASE("bad input: a box declared as an open shell is a solid, not a sheet",
          "[bad_input][cad]") {
  const auto data = test::cad_data_dir();
  if (!data) return;
  const fs::path file = *data / "occt_box_openshell_closed.stp";
  const CadInfo info = describe(file);
  REQUIRE(info.bodies.size() == 1);
  CHECK(info.bodies[0].kind == "solid");
  CHECK(info.bodies[0].closed);
  CHECK_FALSE(info.bodies[0].sheet);
  CHECK(info.faces.size() == 6);
  CHECK(info.bodies[0].area == Approx(2400.0));
  CHECK_THROWS_WITH(load_sheet(file), Contains("not a sheet of constant thickness"));
  expect_cli_failure(file, test::scratch_dir("bad-box") / "out",
                     "not a sheet of constant thickness");
}

TEST_CASE("bad input: a corrupted multi-solid file is refused before OpenCASCADE reads it",
          "[bad_input][cad]") {
  const auto data = test::cad_data_dir();
  if (!data) return;
  const fs::path file = *data / "occt_corrupted_solids.stp";
  CHECK_THROWS_WITH(describe(file), Contains("damaged STEP file") && Contains("does not define"));
  CHECK_THROWS_WITH(load_sheet(file), Contains("damaged STEP file"));
  expect_cli_failure(file, test::scratch_dir("bad-corrupted") / "out", "damaged STEP file");
}

TEST_CASE("bad input: faces that fail BRepCheck or OpenCASCADE's translation still flatten",
          "[bad_input][cad]") {
  const auto data = test::cad_data_dir();
  if (!data) return;
  const fs::path dir = test::scratch_dir("bad-invalid-faces");
  // A trimmed B-spline face whose trim loop fails BRepCheck.
  const CadInfo f45 = describe(*data / "occt_invalid_face_f45.igs");
  REQUIRE(f45.faces.size() == 1);
  CHECK_FALSE(f45.faces[0].valid);
  nlohmann::json report = expect_cli_blank(*data / "occt_invalid_face_f45.igs", dir / "f45");
  // The blank of a curved face is about as large as the face (strain stays small).
  CHECK(report["blank"]["area_mm2"].get<double>() == Approx(f45.faces[0].area).epsilon(0.02));
  // Its trim loop doubles back at one corner, where BRepMesh leaves a stray piece 0.016 mm
  // across: dropped and named, it neither becomes a sliver blank nor cuts a slit into the
  // outline, so the blank is one piece 61.3 mm long.
  CHECK(report["blank"]["outer_contours"] == 1);
  CHECK(report["sheet"]["stitched_vertices"] == 0);
  CHECK(report["blank"]["bbox_mm"][0].get<double>() == Approx(61.32).margin(0.05));
  CHECK(std::count_if(report["warnings"].begin(), report["warnings"].end(), [](const auto& w) {
          return w.template get<std::string>().find("face 0: a stray piece") != std::string::npos;
        }) == 1);
  // A CATIA trimmed surface that other OpenCASCADE readers turn into a null shape.
  const CadInfo t1 = describe(*data / "occt_untranslatable_t1.igs");
  REQUIRE(t1.faces.size() == 1);
  CHECK(t1.free_edges == 20);
  report = expect_cli_blank(*data / "occt_untranslatable_t1.igs", dir / "t1");
  CHECK(report["blank"]["area_mm2"].get<double>() == Approx(t1.faces[0].area).epsilon(0.02));
}

// One B-spline face: a profile extruded along y, whose parameter speed jumps about 500-fold at
// two knots of full multiplicity. Meshed in one parameter plane its triangles folded over (and
// meshing took 20 s); split at the creases it is what it is, a developable surface.
TEST_CASE("bad input: a surface whose parameter speed jumps at creases develops exactly",
          "[bad_input][cad]") {
  const auto data = test::cad_data_dir();
  if (!data) return;
  const fs::path file = *data / "occt_rhino_vz387_panel.igs";
  const CadInfo info = describe(file);
  REQUIRE(info.faces.size() == 1);
  double boundary = 0.0;
  for (const CadEdgeInfo& edge : info.edges) {
    CHECK(edge.free);
    boundary += edge.length;
  }
  CHECK(boundary == Approx(3704.39).margin(0.01));
  const nlohmann::json report = expect_cli_blank(file, test::scratch_dir("bad-speed-jump"));
  CHECK(report["warnings"].empty());
  CHECK(report["distortion"]["strain_rms_percent"].get<double>() < 0.01);
  CHECK(report["blank"]["inner_contours"] == 0);
  // Developed without stretch, the outline is as long as the face's edges and the blank as
  // large as the face.
  CHECK(report["blank"]["perimeter_mm"].get<double>() == Approx(boundary).epsilon(1e-4));
  CHECK(report["blank"]["area_mm2"].get<double>() == Approx(info.faces[0].area).epsilon(1e-4));
}

// The sewn T4 panel: one doubly curved face carries three cut-outs, two of them rounded
// triangles. Each comes out in the blank as the same loop of CAD edges, drawn smaller by the
// strain that flattening a doubly curved face needs (6 % rms here).
TEST_CASE("bad input: the T4 panel's cut-outs match their CAD loops, within its strain",
          "[bad_input][cad]") {
  const auto data = test::cad_data_dir();
  if (!data) return;
  const fs::path file = *data / "occt_t4_panel_sewn.stp";
  const CadInfo info = describe(file);
  std::vector<double> cad_loops;
  for (const CadFaceInfo& face : info.faces) {
    for (const std::vector<int>& hole : face.hole_edges) {
      double length = 0.0;
      for (const int edge : hole) length += info.edges.at(static_cast<size_t>(edge)).length;
      cad_loops.push_back(length);
    }
  }
  REQUIRE(cad_loops.size() == 3);
  const fs::path out = test::scratch_dir("bad-t4-holes");
  const nlohmann::json report = expect_cli_blank(file, out);
  const double rms = report["distortion"]["strain_rms_percent"].get<double>() / 100.0;
  CHECK(rms < 0.07);
  std::vector<double> blank_loops;
  const nlohmann::json dxf = test::read_dxf(out / "occt_t4_panel_sewn.dxf");
  for (const nlohmann::json& entity : dxf["entities"]) {
    if (entity["layer"] == "HOLES") {
      CHECK(entity["closed"] == true);
      blank_loops.push_back(entity["length"].get<double>());
    }
  }
  REQUIRE(blank_loops.size() == 3);
  std::sort(cad_loops.begin(), cad_loops.end());
  std::sort(blank_loops.begin(), blank_loops.end());
  for (size_t h = 0; h < 3; ++h) {
    INFO("cut-out " << h << ": CAD loop " << cad_loops[h] << " mm, blank " << blank_loops[h]
                    << " mm");
    CHECK(blank_loops[h] < cad_loops[h]);  // 3-7 % shorter, as measured
    CHECK(blank_loops[h] > (1.0 - 1.5 * rms) * cad_loops[h]);
  }
}

TEST_CASE("bad input: an IGES file with a malformed global section is read", "[bad_input][cad]") {
  const auto data = test::cad_data_dir();
  if (!data) return;
  const CadInfo info = describe(*data / "occt_bad_header.igs");
  CHECK(info.format == "IGES");
  REQUIRE(info.faces.size() == 1);
  CHECK(info.faces[0].valid);
  CHECK(info.free_edges == 4);
  CHECK(info.bbox_max[2] - info.bbox_min[2] == Approx(214.198).margin(0.01));
}

TEST_CASE("bad input: a file whose OpenCASCADE bounding box blows up", "[bad_input][cad]") {
  const auto data = test::cad_data_dir();
  if (!data) return;
  const CadInfo info = describe(*data / "occt_rhino_infinite_bbox.stp");
  CHECK(info.faces.size() == 8);
  CHECK(info.bodies.size() == 3);
  CHECK(info.file_unit == "centimetre");
  // The sheets are a few metres across (11.4 m^2 of area in the largest shell): the described
  // size must be theirs, not OpenCASCADE's "infinite" box of +-1e100.
  for (int d = 0; d < 3; ++d) {
    INFO("axis " << d << ": " << info.bbox_min[d] << " .. " << info.bbox_max[d]);
    CHECK(std::isfinite(info.bbox_min[d]));
    CHECK(info.bbox_max[d] - info.bbox_min[d] < 1e5);
  }
}

TEST_CASE("bad input: a turbine shell with sliver faces and micro-edges is described",
          "[bad_input][cad]") {
  const auto data = test::cad_data_dir();
  if (!data) return;
  const CadInfo info = describe(*data / "occt_turbine_open_shell.stp");
  REQUIRE(info.bodies.size() == 1);
  CHECK(info.bodies[0].kind == "shell");
  CHECK_FALSE(info.bodies[0].closed);
  CHECK(info.faces.size() == 53);
  CHECK(info.bbox_max[0] - info.bbox_min[0] == Approx(64.0).margin(0.01));
}

TEST_CASE("bad input: a tiny shell with a reversed face never crashes the command line",
          "[bad_input][cad]") {
  const auto data = test::cad_data_dir();
  if (!data) return;
  const fs::path file = *data / "occt_tiny_invalid_shell.stp";
  const CadInfo info = describe(file);
  CHECK(info.faces.size() == 16);
  const fs::path out = test::scratch_dir("bad-tiny") / "out";
  std::string err;
  const int code = run_blankflat("flatten " + quoted(file) + " -o " + quoted(out), &err);
  INFO("blankflat said: " << err);
  // Either the blank (all three outputs) or a one-line error and nothing written.
  REQUIRE((code == 0 || code == 1));
  if (code == 0) {
    for (const char* suffix : {".dxf", ".svg", ".json"}) {
      CHECK(fs::is_regular_file(out / (std::string("occt_tiny_invalid_shell") + suffix)));
    }
  } else {
    CHECK(std::count(err.begin(), err.end(), '\n') == 1);
    CHECK(folder_is_empty(out));
  }
}

/// Batches `bad` beside a good square in a fresh scratch folder `name`: the run fails (exit 1),
/// the good part comes out, the bad one alone fails. Returns the batch summary.
nlohmann::json batch_beside_good_part(const fs::path& bad, const std::string& name) {
  const fs::path dir = test::scratch_dir(name);
  write_mesh(dir / "good.obj", square());
  std::string err;
  const int code = run_blankflat(
      "batch -j 2 " + quoted(bad) + " " + quoted(dir / "good.obj") + " -o " + quoted(dir / "out"),
      &err);
  INFO("blankflat batch said: " << err);
  CHECK(code == 1);
  const nlohmann::json summary = nlohmann::json::parse(read_bytes(dir / "out" / "summary.json"));
  CHECK(summary["counts"]["ok"] == 1);
  CHECK(summary["counts"]["failed"] == 1);
  return summary;
}

TEST_CASE("bad input: a solid on an open shell fails alone in a batch", "[bad_input][cad]") {
  const auto data = test::cad_data_dir();
  if (!data) return;
  // OpenCASCADE 7.6 crashes reading this file (a solid on an open shell that refers to an
  // instance the file never defines). The text check refuses it before OpenCASCADE sees it;
  // should that ever miss, the batch's worker processes still contain the crash. Either way the
  // good part beside it must not suffer.
  const nlohmann::json summary =
      batch_beside_good_part(*data / "occt_msb_on_open_shell.step", "bad-batch");
  for (const nlohmann::json& part : summary["parts"]) {
    const std::string input = part["input"];
    if (input.find("occt_msb_on_open_shell") != std::string::npos) {
      CHECK(part["status"] == "failed");
      CHECK_THAT(part["error"].get<std::string>(),
                 Contains("damaged STEP file: #17 refers to #18"));
    } else {
      CHECK(part["status"] == "ok");
    }
  }
}

TEST_CASE("bad input: a coarse run on a CAD curve is written as the arc through its vertices",
          "[bad_input][fuzz]") {
  // fuzz/corpus/fuzz_contours/regression-area-mismatch (once reported by fuzz_contours as an
  // area mismatch): a jittered 2 x 5 grid with notches and filler in which the two legs of the
  // right triangle 12-13-15 are tagged as one CAD curve. A CAD curve passes through its
  // vertices, so the run 15-12-13 is the arc through those three points: by Thales, the half
  // circle on the hypotenuse 13-15. That blank is the chord plus the half disc; every other blank
  // is its triangle.
  const auto [options, mesh] =
      contour_case(corpus_file("fuzz_contours", "regression-area-mismatch"));
  REQUIRE(mesh.edge_tags.size() == 4);
  const Eigen::Matrix<double, Eigen::Dynamic, 2> uv = mesh.V.leftCols(2);
  const auto triangle_area = [&](int a, int b, int c) {
    const Eigen::Vector2d u = uv.row(b) - uv.row(a), v = uv.row(c) - uv.row(a);
    return 0.5 * (u.x() * v.y() - u.y() * v.x());
  };
  double triangles = 0.0;
  int real = 0;
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    if (mesh.face_tags[t] == kFillerTag) continue;
    triangles += triangle_area(mesh.F(t, 0), mesh.F(t, 1), mesh.F(t, 2));
    ++real;
  }
  const Eigen::Vector2d p13 = uv.row(13).transpose(), p15 = uv.row(15).transpose();
  const double radius = 0.5 * (p15 - p13).norm();
  REQUIRE((uv.row(12) - 0.5 * (uv.row(13) + uv.row(15))).norm() ==
          Approx(radius));  // right angle at 12

  const std::vector<Blank> blanks = extract_blanks(mesh, uv, options);
  REQUIRE(static_cast<int>(blanks.size()) == real);
  double area = 0.0;
  int half_discs = 0;
  for (const Blank& blank : blanks) {
    CHECK(blank.holes.empty());
    area += signed_area(blank.outer);
    if (blank.outer.points.size() == 3) continue;
    ++half_discs;
    REQUIRE(blank.outer.points.size() == 2);
    CHECK((blank.outer.points[0] - p13).norm() < 1e-9);
    CHECK((blank.outer.points[1] - p15).norm() < 1e-9);
    REQUIRE(blank.outer.bulges.size() == 2);
    CHECK(blank.outer.bulges[0] == 0.0);          // the chord 13-15
    CHECK(blank.outer.bulges[1] == Approx(1.0));  // then 180 degrees counter-clockwise through 12
    CHECK(signed_area(blank.outer) == Approx(M_PI * radius * radius / 2));
  }
  CHECK(half_discs == 1);
  CHECK(area ==
        Approx(triangles - triangle_area(12, 13, 15) + M_PI * radius * radius / 2).epsilon(1e-9));
}

/// describe(), load_sheet() and `blankflat flatten` all refuse the fuzz regression `name` of
/// fuzz/corpus/<target>/ with an error that names the file and says `what`.
void expect_cad_refusal(const std::string& target, const std::string& name,
                        const std::string& what) {
  const fs::path file = corpus_file(target, name);
  CHECK_THROWS_WITH(describe(file), Contains(name) && Contains(what));
  CHECK_THROWS_WITH(load_sheet(file), Contains(name) && Contains(what));
  expect_cli_failure(file, test::scratch_dir("bad-" + fs::path(name).stem().string()) / "out",
                     what);
}

TEST_CASE("bad input: an IGES file whose roots translate to nothing is refused, not a crash",
          "[bad_input][fuzz][cad]") {
  // regression-null-root.igs (found by fuzz_cad_igs): a damaged copy of samples/plate.igs whose
  // roots give null shapes. Putting those into one compound crashed; now its entity that
  // OpenCASCADE could not read stops it first.
  expect_cad_refusal(
      "fuzz_cad_igs", "regression-null-root.igs",
      "damaged IGES file: entity 190 at directory line 3: OpenCASCADE could not read it");
}

TEST_CASE(
    "bad input: STEP references of the wrong type are refused before OpenCASCADE translates them",
    "[bad_input][fuzz][cad]") {
  // OpenCASCADE 7.6 keeps a reference of the wrong type as a null handle and crashes
  // dereferencing it in the translation. The closed tube sample with an EDGE_LOOP that lists a
  // CARTESIAN_POINT instead of an ORIENTED_EDGE (made by hand from the find below; crashed in
  // StepShape_OrientedEdge::EdgeElement):
  expect_cad_refusal(
      "fuzz_cad_step", "regression-edge-loop-lists-a-point.step",
      "damaged STEP file: #19 (EDGE_LOOP): parameter 1 (oriented_edge): Entity has illegal type");
  // Found by fuzz_cad_step: a pcurve whose definitional representation lists #86, a LINE
  // written with "`" for "=" that OpenCASCADE keeps as an unknown entity; the representation
  // may hold any item, so the read records no fault (crashed in StepToGeom::MakeCurve2d):
  expect_cad_refusal("fuzz_cad_step", "regression-pcurve-of-a-broken-line.step",
                     "damaged STEP file: #84 (PCURVE): its definitional representation does not "
                     "start with a curve");
}

TEST_CASE(
    "bad input: STEP instances that refer back to themselves are refused before OpenCASCADE reads "
    "them",
    "[bad_input][fuzz][cad]") {
  // Found by fuzz_cad_step. OpenCASCADE 7.6 follows such a cycle until its stack overflows, or
  // reaches a reference of the wrong type on the way. An oriented edge whose edge is itself
  // (the find's stray NUL bytes taken out):
  expect_cad_refusal("fuzz_cad_step", "regression-oriented-edge-of-itself.step",
                     "damaged STEP file: #91 refers back to itself (#91 -> #91)");
  // The tube's EDGE_LOOP listing the representation that holds it (crashed in
  // StepShape_OrientedEdge::EdgeElement):
  expect_cad_refusal("fuzz_cad_step", "regression-edge-loop-lists-a-representation.step",
                     "#19 -> #10");
  // A pcurve's VECTOR whose direction is the SURFACE_CURVE of that pcurve (crashed in
  // StepGeom_Direction::NbDirectionRatios):
  expect_cad_refusal("fuzz_cad_step", "regression-vector-along-its-own-curve.step", "#88 -> #78");
}

TEST_CASE("bad input: a STEP instance number longer than any integer is read without overflow",
          "[bad_input][fuzz][cad]") {
  // Found by fuzz_cad_step: a reference of 111 digits overflowed the text check's number (a
  // failure under UndefinedBehaviorSanitizer). It saturates, and names no instance of the file.
  const fs::path file = test::scratch_dir("bad-long-number") / "long.step";
  write_bytes(file, "ISO-10303-21;\nHEADER;\nENDSEC;\nDATA;\n#1=ADVANCED_FACE('',(#" +
                        std::string(111, '1') + "),#1,.T.);\nENDSEC;\nEND-ISO-10303-21;\n");
  CHECK_THROWS_WITH(
      load_sheet(file),
      Contains(
          "damaged STEP file: #1 refers to #9223372036854775807, which the file does not define"));
}

TEST_CASE("bad input: a cycle among STEP instances numbered far apart is found",
          "[bad_input][cad]") {
  // Instance numbers need not be compact: these three are numbered as no exporter would, so the
  // text check cannot index them by number, and must still follow #5 -> #900000000000 -> #7 -> #5.
  const fs::path file = test::scratch_dir("bad-sparse-cycle") / "sparse.step";
  write_bytes(file,
              "ISO-10303-21;\nHEADER;\nENDSEC;\nDATA;\n#3=CARTESIAN_POINT('',(0.,0.,0.));\n"
              "#5=ORIENTED_EDGE('',*,*,#900000000000,.T.);\n#900000000000=EDGE_LOOP('',(#7));\n"
              "#7=FACE_BOUND('',#5,.T.);\nENDSEC;\nEND-ISO-10303-21;\n");
  CHECK_THROWS_WITH(load_sheet(file),
                    Contains("damaged STEP file: #5 refers back to itself (#5 -> #900000000000 -> "
                             "#7 -> #5)"));
}

TEST_CASE("bad input: a STEP whose solid-angle unit is malformed, as some writers make it, is read",
          "[bad_input][cad]") {
  // Spatial InterOp writes SI_UNIT with the wrong count of parameters for the steradian unit
  // ("Count of Parameters is not 2 for si_unit"). No shape translation reads that unit, and
  // OpenCASCADE reads the file; so must the text check. The other units are still checked.
  const std::string text = read_bytes(test::samples_dir() / "bracket_z.step");
  const std::string good = "SI_UNIT($,.STERADIAN.)";
  const size_t at = text.find(good);
  REQUIRE(at != std::string::npos);
  const fs::path dir = test::scratch_dir("bad-steradian");
  for (const std::string& written :
       {std::string("SI_UNIT(.STERADIAN.)"), std::string("SI_UNIT($,.STERADIAN.,$)")}) {
    INFO(written);
    std::string edited = text;
    edited.replace(at, good.size(), written);
    write_bytes(dir / "part.step", edited);
    const CadSheet sheet = load_sheet(dir / "part.step");
    CHECK(sheet.solids == 1);
    CHECK(sheet.thickness == Approx(2.0).margin(1e-9));
  }
  // The blank of the file so written is the generated bracket's own: its analytic flat length
  // at K 0.5 (samples/expected.json).
  std::ifstream truth(test::samples_dir() / "expected.json");
  const double length = nlohmann::json::parse(truth)["bracket_z.step"]["flat_length"]["k0.5"];
  const nlohmann::json report = expect_cli_blank(dir / "part.step", dir / "out");
  CHECK(report["blank"]["bbox_mm"][0].get<double>() == Approx(length).margin(1e-3));
  std::string edited = text;
  const std::string metre = "SI_UNIT(.MILLI.,.METRE.)";
  REQUIRE(edited.find(metre) != std::string::npos);
  edited.replace(edited.find(metre), metre.size(), "SI_UNIT(.METRE.)");
  write_bytes(dir / "length.step", edited);
  CHECK_THROWS_WITH(load_sheet(dir / "length.step"), Contains("Count of Parameters is not 2"));
}

TEST_CASE(
    "bad input: STEP statements that OpenCASCADE cannot parse are refused before it reads them",
    "[bad_input][fuzz][cad]") {
  // Found by fuzz_cad_step (reduced by hand). OpenCASCADE 7.6 makes records of the pieces and
  // leaks some of them; under LeakSanitizer this test fails if it reads such a file. A string
  // that never closes, so the DATA section runs to the end of the file:
  expect_cad_refusal("fuzz_cad_step", "regression-runaway-string.step",
                     "damaged STEP file: the DATA section does not end (no ENDSEC after #1)");
  // Found by fuzz_cad_step, made from the tube sample by hand: NUL bytes after an instance's
  // number, which OpenCASCADE takes for the end of a token; it lost the point and crashed in
  // StepToTopoDS_TranslateVertex.
  expect_cad_refusal(
      "fuzz_cad_step", "regression-nul-in-an-instance.step",
      "damaged STEP file: byte 1362 is the control character 0x00, which no STEP text holds");
  // A string that swallows half of the next instance, an ENDSEC, and after it a complex
  // instance without its closing parenthesis:
  expect_cad_refusal("fuzz_cad_step", "regression-records-after-the-data.step",
                     "damaged STEP file: #1 opens and closes different numbers of parentheses");
}

TEST_CASE(
    "bad input: IGES directory entries lost or run together are refused before OpenCASCADE reads "
    "them",
    "[bad_input][fuzz][cad]") {
  // Found by fuzz_cad_igs. OpenCASCADE 7.6 reads a pointer to a lost entry as a null entity:
  // a loop whose edge list is gone (crashed in IGESSolid_ToolLoop::ReadOwnParams, while
  // reading the file),
  expect_cad_refusal(
      "fuzz_cad_igs", "regression-lost-directory-entries.igs",
      "damaged IGES file: directory line 13 is missing (the next one is numbered 15)");
  // an edge list whose curves and vertex lists point at the wrong entries (crashed in
  // IGESSolid_VertexList::NbVertices),
  expect_cad_refusal(
      "fuzz_cad_igs", "regression-null-vertex-list.igs",
      "damaged IGES file: directory line 15 is missing (the next one is numbered 16)");
  // a trimmed surface whose entities have no parameter data, so its curve on the surface
  // lacks its 3D curve (crashed in IGESToBRep_TopoCurve::TransferCurveOnSurface),
  expect_cad_refusal(
      "fuzz_cad_igs", "regression-curve-on-empty-entities.igs",
      "damaged IGES file: directory line 19 is missing (the next one is numbered 0)");
  // and a trimmed surface whose directory repeats, so that it lists itself among its
  // properties (leaked every entity).
  expect_cad_refusal(
      "fuzz_cad_igs", "regression-entities-leak.igs",
      "damaged IGES file: directory line 33 is missing (the next one is numbered 3)");
}

/// A copy of the IGES file `source` with `from` replaced by `to` on its parameter line `line`
/// (1-based, within the data columns 1-64), every column after them kept in place.
fs::path damaged_iges(const fs::path& source, const std::string& name, int line,
                      const std::string& from, const std::string& to) {
  std::istringstream in(read_bytes(source));
  std::string text, record;
  char sequence[9];
  std::snprintf(sequence, sizeof sequence, "P%07d", line);
  while (std::getline(in, record)) {
    if (record.size() == 80 && record.compare(72, 8, sequence) == 0) {
      std::string data = record.substr(0, 64);
      REQUIRE(data.find(from) != std::string::npos);
      data.replace(data.find(from), from.size(), to);
      data = data.substr(0, data.find_last_not_of(' ') + 1);
      REQUIRE(data.size() <= 64);
      record = data + std::string(64 - data.size(), ' ') + record.substr(64);
    }
    text += record + "\n";
  }
  const fs::path file = test::scratch_dir("bad-iges-edits") / name;
  write_bytes(file, text);
  return file;
}

TEST_CASE(
    "bad input: IGES parameter lines lost and B-splines short of parameters are refused before "
    "OpenCASCADE reads them",
    "[bad_input][fuzz][cad]") {
  // regression-parameter-lines-lost.igs (found by fuzz_cad_igs): samples/bspline_panel.igs with
  // 64 parameter lines gone and its end cut off. Its B-spline curves then read other entities'
  // parameters, and OpenCASCADE 7.6 crashed in IGESGeom_BSplineCurve::Init on the weights it
  // never read.
  expect_cad_refusal(
      "fuzz_cad_igs", "regression-parameter-lines-lost.igs",
      "damaged IGES file: parameter line 20 is missing (the next one is numbered 84)");
  // The same crash from one number: the panel's first trim curve (upper index 6) claiming an
  // upper index of 60.
  const fs::path panel = test::samples_dir() / "bspline_panel.igs";
  const fs::path curve = damaged_iges(panel, "curve-index-60.igs", 53, "126,6,3,", "126,60,3,");
  const std::string short_of =
      "damaged IGES file: entity 126 at directory line 11: the B-spline has 51 of the 318 "
      "parameters its indices and degrees call for";
  CHECK_THROWS_WITH(describe(curve), Contains(short_of));
  CHECK_THROWS_WITH(load_sheet(curve), Contains(short_of));
  // A negative degree, and a surface (type 128) claiming more poles than it lists.
  CHECK_THROWS_WITH(
      load_sheet(damaged_iges(panel, "curve-degree-minus-3.igs", 53, "126,6,3,", "126,6,-3,")),
      Contains("entity 126 at directory line 11: its upper indices and degrees are not all whole "
               "numbers of at least 0"));
  CHECK_THROWS_WITH(
      load_sheet(damaged_iges(panel, "surface-index-80.igs", 3, "128,8,6,3,3,", "128,80,6,3,3,")),
      Contains("entity 128 at directory line 5: the B-spline has 290 of the 2378 parameters"));
  // The untouched panel passes the same checks.
  CHECK(load_sheet(damaged_iges(panel, "unchanged.igs", 53, "126,6,3,", "126,6,3,"))
            .mesh.triangle_count() > 0);
}

TEST_CASE(
    "bad input: IGES lines not 80 columns wide or without a section letter are refused before "
    "OpenCASCADE reads them",
    "[bad_input][fuzz][cad]") {
  // Both found by fuzz_cad_igs. regression-no-global-section.igs: the plate reduced to two
  // garbled lines; looking for the delimiters its missing global section declares threw
  // std::out_of_range.
  expect_cad_refusal("fuzz_cad_igs", "regression-no-global-section.igs",
                     "damaged IGES file: line 1 has 96 columns, not the 80 of every IGES line");
  // regression-short-lines.igs: three lines of 96, 39 and 43 columns, on which OpenCASCADE
  // 7.6's line reader crashed (in iges_newparam).
  expect_cad_refusal("fuzz_cad_igs", "regression-short-lines.igs",
                     "damaged IGES file: line 1 has 96 columns, not the 80 of every IGES line");
  // The plate by hand, its fourth line's section letter G a Q (as in a find of fuzz_cad_igs).
  std::string plate = read_bytes(corpus_file("fuzz_cad_igs", "plate.igs"));
  const size_t fourth = [&] {
    size_t at = 0;
    for (int k = 0; k < 3; ++k) at = plate.find('\n', at) + 1;
    return at;
  }();
  REQUIRE(plate[fourth + 72] == 'G');
  plate[fourth + 72] = 'Q';
  const fs::path unlettered = test::scratch_dir("bad-iges-edits") / "no-section-letter.igs";
  write_bytes(unlettered, plate);
  CHECK_THROWS_WITH(
      load_sheet(unlettered),
      Contains("damaged IGES file: line 4 has no section letter (S, G, D, P or T) in column 73"));
}

TEST_CASE(
    "bad input: an IGES B-rep loop whose edge names no list is refused before OpenCASCADE reads it",
    "[bad_input][fuzz][cad]") {
  // regression-loop-runs-out.igs (found by fuzz_cad_igs): the plate's loop claiming 103
  // parameter curves on its third edge, so that its fourth edge is read from beyond its
  // parameters; OpenCASCADE 7.6 crashed in IGESSolid_ToolLoop::ReadOwnParams on the null edge
  // list it got.
  expect_cad_refusal("fuzz_cad_igs", "regression-loop-runs-out.igs",
                     "damaged IGES file: entity 508 at directory line 11: edge 4 of 4 is missing "
                     "or not given in numbers");
  // The plate by hand, its loop's first edge naming directory line 0 (the same null).
  const fs::path plate = corpus_file("fuzz_cad_igs", "plate.igs");
  CHECK_THROWS_WITH(
      load_sheet(damaged_iges(plate, "loop-edge-0.igs", 6, "508,4,0,13,", "508,4,0,0,")),
      Contains("entity 508 at directory line 11: edge 1 of 4: its list pointer 0 names no vertex "
               "or edge list"));
}

TEST_CASE(
    "bad input: an IGES face without loops and an IGES file holding a NUL are refused before "
    "OpenCASCADE reads them",
    "[bad_input][fuzz][cad]") {
  // regression-nul-in-directory.igs (found by fuzz_cad_igs): the plate with a NUL in its
  // directory, which OpenCASCADE 7.6 reads as a face without loops; it made no loop array and
  // crashed in IGESSolid_Face::Init on it.
  expect_cad_refusal(
      "fuzz_cad_igs", "regression-nul-in-directory.igs",
      "damaged IGES file: byte 1280 is the control character 0x00, which no IGES text holds");
  // The same crash by hand: the plate's face claiming 0 loops.
  const fs::path plate = corpus_file("fuzz_cad_igs", "plate.igs");
  CHECK_THROWS_WITH(load_sheet(damaged_iges(plate, "face-without-loops.igs", 1, "510,3,1,1,11;",
                                            "510,3,0,1,11;")),
                    Contains("entity 510 at directory line 1: its number of loops is not a whole "
                             "number of at least 1"));
  // regression-blank-inside-a-number.igs (found by fuzz_cad_igs): the face's loop count "1 1",
  // which OpenCASCADE cannot read as a number either, so the face had no loops again.
  expect_cad_refusal("fuzz_cad_igs", "regression-blank-inside-a-number.igs",
                     "damaged IGES file: entity 510 at directory line 1: its parameter 2 (\"1 1\") "
                     "is neither a number nor a string");
}

TEST_CASE(
    "bad input: an IGES parameter that is neither a number nor a string is refused before "
    "OpenCASCADE reads it",
    "[bad_input][fuzz][cad]") {
  // regression-garbled-coordinate.igs (cut down from a find of fuzz_cad_igs): the plate with
  // the last coordinate of one edge's line (110) ending in byte 0xae instead of '.'.
  // OpenCASCADE 7.6 read the line as a failed entity and crashed building the loop's wire
  // from it (in ShapeExtend_WireData::NbEdges, during the translation).
  expect_cad_refusal("fuzz_cad_igs", "regression-garbled-coordinate.igs",
                     "damaged IGES file: entity 110 at directory line 15: its parameter 6 (\"0?\") "
                     "is neither a number nor a string");
  // The same by hand, a letter for that coordinate; numbers in every IGES form still pass.
  const fs::path plate = corpus_file("fuzz_cad_igs", "plate.igs");
  CHECK_THROWS_WITH(load_sheet(damaged_iges(plate, "coordinate-x.igs", 8, "10.,0.;", "10.,x;")),
                    Contains("its parameter 6 (\"x\") is neither a number nor a string"));
  CHECK(load_sheet(damaged_iges(plate, "coordinate-forms.igs", 8, "110,0.,0.,0.,0.,10.,0.;",
                                "110,+0,.0,0.0E0,0D+0,1.0D1,-0.;"))
            .mesh.triangle_count() > 0);
}

TEST_CASE(
    "bad input: an IGES trimmed surface that is a part of itself is refused before OpenCASCADE "
    "reads it",
    "[bad_input][fuzz][cad]") {
  // regression-part-of-itself.igs (found by fuzz_cad_igs): the cylinder patch whose boundary
  // (a curve on a surface, 142) names the trimmed surface (144) it bounds as its surface.
  // OpenCASCADE's reference-counted entities never free such a cycle: a leak on every read.
  // The cycle is named from its entity that comes first in the file.
  expect_cad_refusal("fuzz_cad_igs", "regression-part-of-itself.igs",
                     "damaged IGES file: directory line 1 is a part of itself (1 -> 9 -> 1)");
  // That one change by hand.
  const fs::path patch = corpus_file("fuzz_cad_igs", "cylinder_patch.igs");
  CHECK_THROWS_WITH(
      load_sheet(damaged_iges(patch, "boundary-on-itself.igs", 5, "142,0,3,", "142,0,1,")),
      Contains("damaged IGES file: directory line 1 is a part of itself (1 -> 9 -> 1)"));
}

TEST_CASE("bad input: an IGES B-rep list indexed beyond its end is refused",
          "[bad_input][fuzz][cad]") {
  // The plate sample by hand, its edge list's first edge starting at vertex 9 of 4, which
  // OpenCASCADE would read from beyond the end of the list:
  expect_cad_refusal("fuzz_cad_igs", "regression-vertex-out-of-range.igs",
                     "damaged IGES file: entity 504 at directory line 13: edge 1: its start vertex "
                     "is number 9 of a list of 4");
}

TEST_CASE("bad input: an IGES vertex list that is its own property is read and freed",
          "[bad_input][fuzz][cad]") {
  // The plate sample by hand, its vertex list naming itself as its one property (as the
  // repeated directory of regression-entities-leak.igs did). OpenCASCADE's reference-counted
  // entities never free such a cycle; the reader drops those references when it is done, and
  // under LeakSanitizer this test fails if any entity is left behind.
  const fs::path file = corpus_file("fuzz_cad_igs", "regression-own-property.igs");
  CHECK(describe(file).faces.size() == 1);
  const CadSheet sheet = load_sheet(file);
  CHECK(sheet.mesh.triangle_count() > 0);
}

/// fuzz_flatten's contract: flatten() returns a finite pattern with no flipped triangle, or
/// throws Error with a message `refusal` matches.
template <class Matcher>
void flattens_or_refuses(const TriMesh& mesh, const FlattenOptions& options,
                         const Matcher& refusal) {
  try {
    const FlatResult r = flatten(mesh, options);
    CHECK(r.uv.allFinite());
    CHECK(r.distortion.flipped_triangles == 0);
  } catch (const Error& e) {
    CHECK_THAT(e.what(), refusal);
  }
}

TEST_CASE("bad input: a sheet found by fuzz_flatten that folds in every layout is refused",
          "[bad_input][fuzz]") {
  // A fuzz_flatten input: a jittered, lifted 4 x 4 grid with notches (25 vertices, 30
  // triangles, one boundary walk), standard method, two-node constraint, 21 iterations. Its
  // Euler characteristic is 0, not a disk's 1: a notch touches a hole at one vertex, and both
  // the initial graph and Tutte's circle fold a triangle. Without release iterations those are
  // the only layouts tried, and flatten refuses the sheet instead of returning a folded
  // pattern. With the fuzzer's 21 iterations the release may unfold it; then the pattern must
  // be free of flips.
  const std::string hex =
      "00000014020201027c2999fdafe593253cd654af4dfad71427a0aeb3fee9232f8af2211f9ee491c5b10becb5563b"
      "fc1e6f93407e7c2999fdafe593253cd654af4d5dfad71427a0aeb3fee9232f8af2211fcbc8fe295546dccd8ee5fe"
      "ffff7f8ed4b7c2764d2a5a4d767706f8d6bda3ff24ff24ff24ff24ff2cff24ff24ff24ff24ff24ff24ff24ff24ff"
      "24ff24ff2400";
  std::vector<std::uint8_t> bytes;
  auto nibble = [](char c) { return c <= '9' ? c - '0' : c - 'a' + 10; };
  for (size_t i = 0; i + 1 < hex.size(); i += 2)
    bytes.push_back(static_cast<std::uint8_t>(16 * nibble(hex[i]) + nibble(hex[i + 1])));
  fuzz::Bytes in(bytes.data(), bytes.size());
  auto [options, mesh] = fuzz::flatten_case(in);
  REQUIRE(options.method == FlattenMethod::standard);
  REQUIRE(options.max_iterations == 21);
  REQUIRE(mesh.triangle_count() == 30);
  REQUIRE(boundary_loops(mesh).size() == 1);
  REQUIRE(euler_characteristic(mesh) == 0);
  const TrapFloatingPoint traps;
  flattens_or_refuses(mesh, options, Contains("folds") && Contains("not a plain disk"));
  options.max_iterations = 0;
  CHECK_THROWS_WITH(flatten(mesh, options), Contains("folds") && Contains("not a plain disk"));
}

TEST_CASE("bad input: a zero pivot in the initial graph is reported, not trapped",
          "[bad_input][fuzz]") {
  // fuzz/corpus/fuzz_flatten/regression-zero-pivot-under-traps (found by fuzz_flatten): CHOLMOD
  // divides by a pivot before it finds the pivot is not positive and reports it; with the
  // caller's floating-point traps on, that division stopped the process.
  const std::string bytes =
      read_bytes(corpus_file("fuzz_flatten", "regression-zero-pivot-under-traps"));
  fuzz::Bytes in(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  auto [options, mesh] = fuzz::flatten_case(in);
  const TrapFloatingPoint traps;
  flattens_or_refuses(mesh, options, Catch::Matchers::StartsWith("flatten: "));
}

TEST_CASE("bad input: a needle triangle is refused, not divided by its zero angle",
          "[bad_input][fuzz]") {
  // fuzz/corpus/fuzz_flatten/regression-needle-triangle (found by fuzz_flatten): a lifted 2 x 2
  // grid with vertex 1 moved onto vertex 0 but for -5.3e-137 mm, so triangle 0 is a needle. Its
  // height onto that short edge passed the degenerate check; its zero angle at the far corner
  // reached the angle distortion as 0 / 0.
  const std::string bytes = read_bytes(corpus_file("fuzz_flatten", "regression-needle-triangle"));
  fuzz::Bytes in(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  auto [options, mesh] = fuzz::flatten_case(in);
  REQUIRE(mesh.vertex_count() == 9);
  REQUIRE(std::abs(mesh.V(1, 0)) < 1e-136);
  const TrapFloatingPoint traps;
  CHECK_THROWS_WITH(flatten(mesh, options), Contains("triangle 0 is degenerate"));
}

TEST_CASE("bad input: a sheet made only of hole filler is refused, not divided by its zero area",
          "[bad_input][fuzz]") {
  // fuzz/corpus/fuzz_flatten/regression-all-filler (found by fuzz_flatten): a flat 2 x 2 grid
  // whose triangles are all tagged as filler. The initial graph was scaled by the real area
  // over the flat real area, 0 / 0, which the floating-point traps caught.
  TriMesh mesh;
  mesh.V.resize(9, 3);
  for (int i = 0; i < 9; ++i) mesh.V.row(i) << 10.0 * (i % 3), 10.0 * (i / 3), 0.0;
  mesh.F.resize(8, 3);
  for (int cell = 0; cell < 4; ++cell) {
    const int v = cell % 2 + 3 * (cell / 2);
    mesh.F.row(2 * cell) << v, v + 1, v + 4;
    mesh.F.row(2 * cell + 1) << v, v + 4, v + 3;
  }
  mesh.face_tags = Eigen::VectorXi::Constant(8, kFillerTag);
  const TrapFloatingPoint traps;
  CHECK_THROWS_WITH(flatten(mesh), Contains("every triangle is hole filler"));
  mesh.face_tags(3) = 0;  // one real triangle is enough
  const FlatResult r = flatten(mesh);
  CHECK(r.distortion.flipped_triangles == 0);
  CHECK(r.distortion.strain_max_percent < 1e-6);
}

TEST_CASE("bad input: a CAD line that bends in the flat pattern follows its chords",
          "[bad_input][fuzz]") {
  // fuzz/corpus/fuzz_contours/regression-bent-line (found by fuzz_contours): one right triangle
  // (legs 10 mm) whose two legs are tagged as the same straight CAD edge. That edge bends by 90
  // degrees, so it is written as what it became, the two legs, and not as an arc through the
  // three corners, which added a half disc of 78.5 mm^2 to the 50 mm^2 triangle.
  const auto [options, mesh] = contour_case(corpus_file("fuzz_contours", "regression-bent-line"));
  REQUIRE(mesh.triangle_count() == 1);
  REQUIRE(mesh.curves[0].kind == CurveKind::line);
  const std::vector<Blank> blanks = extract_blanks(mesh, mesh.V.leftCols(2), options);
  REQUIRE(blanks.size() == 1);
  const Contour& outer = blanks[0].outer;
  CHECK(outer.points.size() == 3);
  CHECK(std::all_of(outer.bulges.begin(), outer.bulges.end(), [](double b) { return b == 0.0; }));
  CHECK(signed_area(outer) == Approx(50.0).epsilon(1e-3));
  REQUIRE(blanks[0].warnings.size() == 1);
  CHECK_THAT(blanks[0].warnings[0], Contains("straight CAD edge 1 bends"));
}

TEST_CASE("bad input: an arc of a radius that dwarfs the tolerance tessellates",
          "[bad_input][fuzz]") {
  // Found by fuzz_contours (fuzz/corpus/fuzz_contours/regression-flat-arc): a fitted segment of
  // bulge 2.5e-16, whose radius makes 1 - tolerance / radius round to 1, asked for an infinite
  // number of steps. A 10 mm chord of bulge 1e-17 sags by 2.5e-17 mm: it is its chord.
  Contour c;
  c.points = {{0.0, 0.0}, {10.0, 0.0}};
  c.bulges = {1e-17, 0.0};
  const std::vector<Eigen::Vector2d> points = tessellate(c, 0.01);
  REQUIRE(points.size() >= 2);
  REQUIRE(points.size() < 10);
  for (const Eigen::Vector2d& p : points) {
    CHECK(p.allFinite());
    CHECK(std::abs(p.y()) < 1e-12);
  }
  // The sheet it came from gives its blanks.
  const auto [options, mesh] = contour_case(corpus_file("fuzz_contours", "regression-flat-arc"));
  CHECK(extract_blanks(mesh, mesh.V.leftCols(2), options).size() == 1);
}

TEST_CASE("bad input: contours of an untagged sheet found by fuzz_contours keep its area",
          "[bad_input][fuzz]") {
  // fuzz/corpus/fuzz_contours/regression-area-loss: a jittered 5 x 6 grid with notches, no CAD
  // tags, tolerance 0.01 mm. Its 12 blanks held 1056 mm^2 of the triangles' 1409 mm^2: nearly
  // straight arcs were fitted across corners (see "a nearly straight arc is no excuse to skip a
  // corner" in test_export.cpp).
  const auto [options, mesh] = contour_case(corpus_file("fuzz_contours", "regression-area-loss"));
  REQUIRE(mesh.edge_tags.empty());
  const Eigen::Matrix<double, Eigen::Dynamic, 2> uv = mesh.V.leftCols(2);
  double area = 0.0, perimeter = 0.0;
  for (const Blank& blank : extract_blanks(mesh, uv, options)) {
    area += signed_area(blank.outer);
    perimeter += length(blank.outer);
    for (const Contour& hole : blank.holes) {
      area += signed_area(hole);
      perimeter += length(hole);
    }
  }
  CHECK(std::abs(area - fuzz::real_flat_area(mesh, uv)) <= 2.0 * options.tolerance * perimeter);
}

TEST_CASE(
    "bad input: every file known to crash OpenCASCADE is refused in one line by flatten, info and "
    "batch",
    "[bad_input][cad][crash]") {
  std::vector<fs::path> crashers;
  const fs::path known = test::samples_dir().parent_path() / "fuzz/known-crashes";
  const auto add_parts = [&crashers](const fs::path& folder) {
    for (const auto& entry : fs::directory_iterator(folder)) {
      if (entry.path().extension() != ".md") crashers.push_back(entry.path());
    }
  };
  add_parts(known);
  if (const auto shared = test::crash_data_dir()) add_parts(*shared);
  if (crashers.empty()) return;
  for (const fs::path& file : crashers) {
    // The message says the reader crashed, or, under AddressSanitizer (whose own handler ends the
    // reader with its exit code), that it stopped without a result: damaged either way.
    const std::string damaged = "the file is probably damaged";
    expect_cli_failure(file, test::scratch_dir("crash-flatten") / "out", damaged);
    std::string err;
    const int code = run_blankflat("info " + quoted(file), &err);
    INFO("blankflat info " << file << " said: " << err);
    CHECK(code == 1);
    CHECK(std::count(err.begin(), err.end(), '\n') == 1);
    CHECK_THAT(err, Contains(file.filename().string()) && Contains(damaged));

    const nlohmann::json summary = batch_beside_good_part(file, "crash-batch");
    for (const nlohmann::json& part : summary["parts"]) {
      if (part["status"] == "failed")
        CHECK_THAT(part["error"].get<std::string>(), Contains(damaged));
    }
  }
}
