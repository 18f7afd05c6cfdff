// From a 3D sheet through the flattening to the files: a cylinder patch, whose flat pattern is
// known exactly, written as DXF (read back through ezdxf), SVG, strain map and report.

#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "export/blanks.hpp"
#include "export/dxf.hpp"
#include "export/orient.hpp"
#include "export/report.hpp"
#include "export/svg.hpp"
#include "flatten/flatten.hpp"
#include "support.hpp"
#include "test_export_parts.hpp"

using namespace blankflat;
using namespace blankflat::test;

namespace {

// A cylinder patch of radius r, opening phi and length len, on an n x m grid; its straight
// edges are tagged as CAD lines, its curved edges as CAD circles (they develop into lines).
TriMesh cylinder_patch(double r, double phi, double len, int n, int m) {
  TriMesh mesh;
  mesh.V.resize((n + 1) * (m + 1), 3);
  auto id = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j <= m; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double a = phi * i / n;
      mesh.V.row(id(i, j)) << r * std::cos(a), r * std::sin(a), len * j / m;
    }
  }
  mesh.F.resize(2 * n * m, 3);
  int t = 0;
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < n; ++i) {
      // Counter-clockwise seen from outside the cylinder.
      mesh.F.row(t++) << id(i, j), id(i + 1, j), id(i + 1, j + 1);
      mesh.F.row(t++) << id(i, j), id(i + 1, j + 1), id(i, j + 1);
    }
  }
  mesh.face_tags = Eigen::VectorXi::Zero(mesh.F.rows());
  mesh.curves = {line_curve(1), line_curve(2), circle_curve(3, Eigen::Vector2d::Zero(), r),
                 circle_curve(4, Eigen::Vector2d::Zero(), r)};
  mesh.curves[3].centre.z() = len;
  for (int j = 0; j < m; ++j) {
    mesh.edge_tags.push_back({id(0, j), id(0, j + 1), 0});
    mesh.edge_tags.push_back({id(n, j), id(n, j + 1), 1});
  }
  for (int i = 0; i < n; ++i) {
    mesh.edge_tags.push_back({id(i, 0), id(i + 1, 0), 2});
    mesh.edge_tags.push_back({id(i, m), id(i + 1, m), 3});
  }
  return mesh;
}

}  // namespace

TEST_CASE("a cylinder patch goes from 3D to a DXF rectangle of its exact development",
          "[export][e2e]") {
  const double r = 50.0, phi = kPi / 2.0, len = 60.0;
  const int n = 24, m = 6;
  const TriMesh mesh = cylinder_patch(r, phi, len, n, m);
  // The triangulated patch develops exactly: n chords of the arc by the length.
  const double width = n * 2.0 * r * std::sin(phi / n / 2.0);

  const FlatResult flat = flatten(mesh);
  const Eigen::Matrix<double, Eigen::Dynamic, 2> uv = orient_blanks(mesh, flat.uv);
  const std::vector<Blank> blanks = extract_blanks(mesh, uv);
  REQUIRE(blanks.size() == 1);
  const Contour& outer = blanks[0].outer;
  CHECK(outer.segment_count() == 4);  // four straight sides: the circles came out straight
  CHECK(std::all_of(outer.bulges.begin(), outer.bulges.end(), [](double b) { return b == 0.0; }));
  CHECK(blanks[0].holes.empty());
  const BlankFigures fig = measure_blanks(blanks);
  // Long side on X: the development is 78.5 wide around and 60 long.
  CHECK(fig.bbox_mm.x() == Approx(width).margin(1e-3));
  CHECK(fig.bbox_mm.y() == Approx(len).margin(1e-3));
  CHECK(fig.area_mm2 == Approx(width * len).epsilon(1e-5));

  const auto dir = scratch_dir("export-e2e");
  for (const DxfVersion version : {DxfVersion::r2000, DxfVersion::r12}) {
    DxfOptions options;
    options.version = version;
    const auto file = dir / (version == DxfVersion::r2000 ? "patch.dxf" : "patch-r12.dxf");
    write_dxf(file, blanks, options);
    const nlohmann::json dxf = read_dxf(file);
    INFO(dxf.dump(1));
    CHECK(dxf["audit_errors"] == 0);
    REQUIRE(dxf["entities"].size() == 1);
    CHECK(dxf["entities"][0]["layer"] == "OUTLINE");
    CHECK(dxf["entities"][0]["area"].get<double>() == Approx(width * len).epsilon(1e-5));
    CHECK(dxf["entities"][0]["length"].get<double>() == Approx(2.0 * (width + len)).epsilon(1e-5));
  }
  StrainMapOptions strain;
  strain.title = "cylinder patch";
  write_strain_svg(dir / "patch.strain.svg", mesh, uv, flat.distortion, strain);
  write_svg(dir / "patch.svg", blanks);
  ReportInfo info;
  info.input = "cylinder patch";
  const nlohmann::json report = make_report(mesh, flat, blanks, info);
  CHECK(report["flatten"]["converged"] == true);
  CHECK(report["distortion"]["strain_max_percent"].get<double>() < 0.01);  // developable: no strain
  CHECK(report["distortion"]["flipped_triangles"] == 0);
  CHECK(report["blank"]["min_rect_mm"][0].get<double>() == Approx(width).margin(1e-3));
  CHECK(report["warnings"].empty());
}

TEST_CASE("a blank's straight side is one segment, however many CAD edges run along it",
          "[export][dxf]") {
  // bracket_z: a 40 mm wide strip whose long sides each run along five CAD edges (flanges and
  // bends); its outline is a rectangle of four segments, not twelve.
  const std::filesystem::path out = test::scratch_dir("export-collinear");
  std::string output;
  REQUIRE(test::run(test::quoted(test::blankflat_exe()) + " -q flatten " +
                        test::quoted(test::samples_dir() / "bracket_z.step") + " -o " +
                        test::quoted(out),
                    &output) == 0);
  const nlohmann::json dxf = test::read_dxf(out / "bracket_z.dxf");
  int outlines = 0;
  for (const auto& e : dxf["entities"]) {
    if (e["layer"] != "OUTLINE") continue;
    ++outlines;
    CHECK(e["vertices"] == 4);
  }
  CHECK(outlines == 1);
}
