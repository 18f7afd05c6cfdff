// Sheet preparation: components, gaps, hole classification and filling, seams, refusals, and
// the flat blanks of prepared sheets against their exact developments.

#include <Eigen/Geometry>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <set>

#include "cad/load_sheet.hpp"
#include "core/error.hpp"
#include "flatten/flatten.hpp"
#include "mesh/topology.hpp"
#include "sheet/sheet.hpp"
#include "support.hpp"
#include "testing/sheet_meshes.hpp"

using namespace blankflat;
using namespace blankflat::test;
using Catch::Matchers::Contains;

namespace {

constexpr double kR = 50.0;  // radius of the cylinder patches

HolePatch cylinder_patch() { return hole_patch(0.0, kR * 2.0 * kPi / 3.0, 60.0, on_cylinder(kR)); }

}  // namespace

TEST_CASE("cylinder patch: one outer contour, a round hole and a slot, filled by a faired patch",
          "[sheet]") {
  const HolePatch c = cylinder_patch();
  SheetReport report;
  const auto sheets = prepare_sheets(c.mesh, {}, &report);
  REQUIRE(sheets.size() == 1);
  const Sheet& s = sheets[0];
  REQUIRE(s.holes.size() == 2);
  CHECK(s.holes_filled);
  CHECK(report.holes == 2);
  CHECK(report.seams == 0);
  CHECK(real_triangles(s.mesh) == c.mesh.triangle_count());
  CHECK(s.filler_triangles == s.mesh.triangle_count() - c.mesh.triangle_count());

  // Filled: a disk; the only boundary is the outer rectangle (perimeter 2 (120 deg * R + 60)).
  CHECK(disk_test(s.mesh).is_disk);
  const double perimeter = 2.0 * (2.0 * kPi / 3.0 * kR + 60.0);
  CHECK(loop_length(s.mesh, s.outer) == Approx(perimeter).epsilon(1e-3));

  // Each hole loop is made of the input's own hole vertices, unmoved, and has the hole's size.
  std::vector<double> lengths;
  for (const auto& hole : s.holes) {
    for (int v : hole) {
      REQUIRE(s.source_vertex[v] >= 0);
      CHECK((s.mesh.V.row(v) - c.mesh.V.row(s.source_vertex[v])).norm() == 0.0);
    }
    lengths.push_back(loop_length(s.mesh, hole));
  }
  std::sort(lengths.begin(), lengths.end());
  CHECK(lengths[0] == Approx(kPi * c.hole_diameter).epsilon(2e-3));
  CHECK(lengths[1] == Approx(2 * (c.slot_length - 6.0) + 2 * kPi * 3.0).epsilon(2e-3));

  // The faired filler continues the cylinder: its vertices stay within 0.02 mm of it.
  double worst = 0.0;
  for (int v = 0; v < s.mesh.vertex_count(); ++v)
    if (s.source_vertex[v] < 0)
      worst = std::max(worst, std::abs(s.mesh.V.row(v).head<2>().norm() - kR));
  CHECK(worst < 0.02);
}

TEST_CASE("cylinder patch with HoleHandling::keep stays perforated", "[sheet]") {
  const HolePatch c = cylinder_patch();
  SheetOptions o;
  o.holes = HoleHandling::keep;
  const auto sheets = prepare_sheets(c.mesh, o);
  REQUIRE(sheets.size() == 1);
  CHECK(sheets[0].holes.size() == 2);
  CHECK_FALSE(sheets[0].holes_filled);
  CHECK(sheets[0].mesh.triangle_count() == c.mesh.triangle_count());
  CHECK(boundary_loops(sheets[0].mesh).size() == 3);
}

TEST_CASE("flat washer: the inner circle is a hole, not a tube end", "[sheet]") {
  const Planar p =
      mesh_domain({circle({0, 0}, 40, 96), circle({0, 0}, 10, 48, true)}, {{0, 0}}, 4.0);
  // Tilted plane: the rule must not depend on the sheet's placement.
  const Eigen::Matrix3d rot =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const TriMesh washer = embed(p, [&](const Eigen::Vector2d& uv) {
    return Eigen::Vector3d(rot * Eigen::Vector3d(uv.x(), uv.y(), 5));
  });
  SheetReport report;
  const auto sheets = prepare_sheets(washer, {}, &report);
  REQUIRE(sheets.size() == 1);
  CHECK(sheets[0].seams.empty());
  REQUIRE(sheets[0].holes.size() == 1);
  CHECK(loop_length(sheets[0].mesh, sheets[0].holes[0]) == Approx(2 * kPi * 10).epsilon(2e-3));
  CHECK(loop_length(sheets[0].mesh, sheets[0].outer) == Approx(2 * kPi * 40).epsilon(2e-3));
  CHECK(disk_test(sheets[0].mesh).is_disk);
}

TEST_CASE("closed tube: cut along one straight generator", "[sheet]") {
  const double R = 30.0, L = 80.0;
  const TriMesh tube = closed_tube(R, L, 96, 20);
  SheetReport report;
  const auto sheets = prepare_sheets(tube, {}, &report);
  REQUIRE(sheets.size() == 1);
  const Sheet& s = sheets[0];
  REQUIRE(s.seams.size() == 1);
  CHECK(s.seams[0].source == SeamSource::straight);
  CHECK(s.holes.empty());
  CHECK(disk_test(s.mesh).is_disk);
  // Every seam vertex lies on the generator of the first one (no zig-zag), and the seam runs
  // the tube's whole length.
  const auto& seam = s.seams[0].vertices;
  const Eigen::Vector2d dir = s.mesh.V.row(seam.front()).head<2>().normalized();
  double off = 0.0, zmin = 1e9, zmax = -1e9;
  for (int v : seam) {
    const Eigen::Vector2d p = s.mesh.V.row(v).head<2>();
    off = std::max(off, std::abs(dir.x() * p.y() - dir.y() * p.x()));
    zmin = std::min(zmin, s.mesh.V(v, 2));
    zmax = std::max(zmax, s.mesh.V(v, 2));
  }
  CHECK(off < 1e-9);
  CHECK(zmin == Approx(0.0).margin(1e-12));
  CHECK(zmax == Approx(L));
  // The cut duplicates the seam: the outer loop is both rims plus the seam twice (the seam is
  // a hair longer than L: on odd rows it crosses chords, inside the circle).
  const double rims = 2 * 96 * 2 * R * std::sin(kPi / 96);
  CHECK(loop_length(s.mesh, s.outer) == Approx(rims + 2 * L).epsilon(1e-5));
  // The surface is untouched: the same total area.
  auto area = [](const TriMesh& m) {
    double a = 0;
    for (int f = 0; f < m.triangle_count(); ++f)
      a += 0.5 * (m.V.row(m.F(f, 1)) - m.V.row(m.F(f, 0)))
                     .cross(m.V.row(m.F(f, 2)) - m.V.row(m.F(f, 0)))
                     .norm();
    return a;
  };
  CHECK(area(s.mesh) == Approx(area(tube)).epsilon(1e-12));
}

TEST_CASE("tube whose CAD seam is tagged is cut along it", "[sheet]") {
  TriMesh tube = closed_tube(30.0, 80.0, 48, 8);
  // A seam edge the way a periodic CAD face gives one: the chain of edges 0 -> 48+... along
  // the even-row vertices and odd-row neighbours (a zig-zag, but it is the CAD's).
  CadCurve seam;
  seam.cad_edge = 7;
  seam.kind = CurveKind::line;
  tube.curves.push_back(seam);
  for (int j = 0; j < 8; ++j) tube.edge_tags.push_back({j * 48, (j + 1) * 48, 0});
  const auto sheets = prepare_sheets(tube);
  REQUIRE(sheets.size() == 1);
  REQUIRE(sheets[0].seams.size() == 1);
  CHECK(sheets[0].seams[0].source == SeamSource::cad_edges);
  CHECK(sheets[0].seams[0].vertices.size() == 9);
  CHECK(disk_test(sheets[0].mesh).is_disk);
}

TEST_CASE("cone band: both rims are ends, a seam opens it", "[sheet]") {
  const double alpha = 40.0 * kPi / 180.0;
  const TriMesh band = cone_band(20.0, alpha, 30.0, 90, 12);
  const auto sheets = prepare_sheets(band);
  REQUIRE(sheets.size() == 1);
  const Sheet& s = sheets[0];
  REQUIRE(s.seams.size() == 1);
  CHECK(s.seams[0].source == SeamSource::straight);
  CHECK(s.holes.empty());
  CHECK(disk_test(s.mesh).is_disk);
  // The seam is a generator: every vertex at the first one's polar angle.
  const auto& seam = s.seams[0].vertices;
  const double a0 = std::atan2(s.mesh.V(seam.front(), 1), s.mesh.V(seam.front(), 0));
  for (int v : seam) CHECK(std::atan2(s.mesh.V(v, 1), s.mesh.V(v, 0)) == Approx(a0).margin(1e-9));
}

TEST_CASE("a nearly flat conical washer keeps its inner rim as a hole", "[sheet]") {
  // Half-angle 80 degrees: the inner disk would carry 2 pi (1 - sin 80) = 0.095 rad.
  const TriMesh band = cone_band(10.0, 80.0 * kPi / 180.0, 20.0, 72, 8);
  const auto sheets = prepare_sheets(band);
  REQUIRE(sheets.size() == 1);
  CHECK(sheets[0].seams.empty());
  CHECK(sheets[0].holes.size() == 1);
}

TEST_CASE("two separate sheets become two Sheets with their own vertices", "[sheet]") {
  const TriMesh a = flat_grid({0, 0, 0}, 4, 3, 5, 5);
  const TriMesh b = flat_grid({100, 0, 0}, 2, 2, 5, 5);
  SheetReport report;
  const auto sheets = prepare_sheets(concat(a, b), {}, &report);
  REQUIRE(sheets.size() == 2);
  CHECK(report.sheets == 2);
  CHECK(sheets[0].mesh.triangle_count() == a.triangle_count());
  CHECK(sheets[1].mesh.triangle_count() == b.triangle_count());
  CHECK(loop_length(sheets[0].mesh, sheets[0].outer) == Approx(2 * (20 + 15)));
  CHECK(loop_length(sheets[1].mesh, sheets[1].outer) == Approx(2 * (10 + 10)));
  for (int v = 0; v < sheets[1].mesh.vertex_count(); ++v) {
    const int src = sheets[1].source_vertex[v];
    REQUIRE(src >= a.vertex_count());
    CHECK((sheets[1].mesh.V.row(v) - concat(a, b).V.row(src)).norm() == 0.0);
  }
}

TEST_CASE("a sliver gap between two faces is stitched, and a degenerate triangle is dropped",
          "[sheet]") {
  // Two strips meshed with different spacing, 0.002 mm apart: a crack with T-junctions.
  const TriMesh lower = flat_grid({0, 0, 0}, 5, 2, 2.0, 2.5);
  const TriMesh upper = flat_grid({0, 5.002, 0}, 7, 2, 10.0 / 7, 2.5);
  TriMesh m = concat(lower, upper);
  // A zero-area triangle on the lower strip's far edge.
  const int n = m.vertex_count();
  m.V.conservativeResize(n + 1, 3);
  m.V.row(n) << 5.0, 0.0, 0.0;  // the midpoint of an edge: collinear with its ends
  m.F.conservativeResize(m.triangle_count() + 1, 3);
  m.F.row(m.triangle_count() - 1) << 2, n, 3;
  m.face_tags.conservativeResize(m.triangle_count());
  m.face_tags[m.triangle_count() - 1] = 0;

  SheetReport report;
  const auto sheets = prepare_sheets(m, {}, &report);
  REQUIRE(sheets.size() == 1);
  CHECK(report.degenerate_triangles == 1);
  CHECK(report.stitched_vertices >= 12);
  CHECK(disk_test(sheets[0].mesh).is_disk);
  CHECK(loop_length(sheets[0].mesh, sheets[0].outer) == Approx(2 * (10 + 10.002)).epsilon(1e-6));

  SheetOptions off;
  off.gap_tolerance = 0.0;
  CHECK(prepare_sheets(m, off).size() == 2);
}

TEST_CASE("a tiny boundary loop is a gap and is closed with real triangles", "[sheet]") {
  TriMesh m = flat_grid({0, 0, 0}, 4, 4, 0.1, 0.1);  // 0.1 mm cells
  // Remove one interior triangle: a loop of 0.34 mm.
  Eigen::Matrix<int, Eigen::Dynamic, 3> F(m.triangle_count() - 1, 3);
  F << m.F.topRows(10), m.F.bottomRows(m.triangle_count() - 11);
  m.F = F;
  m.face_tags = Eigen::VectorXi::Zero(F.rows());
  SheetReport report;
  const auto sheets = prepare_sheets(m, {}, &report);
  REQUIRE(sheets.size() == 1);
  CHECK(report.gaps_closed == 1);
  CHECK(sheets[0].holes.empty());
  CHECK(real_triangles(sheets[0].mesh) == m.triangle_count() + 1);
}

TEST_CASE("a closed box is refused with what to do", "[sheet]") {
  CHECK_THROWS_WITH(prepare_sheets(closed_box(20.0)), Contains("closed surface") &&
                                                          Contains("select only the faces") &&
                                                          Contains("cut"));
}

TEST_CASE("a closed box with cut edges opens into a cross", "[sheet]") {
  SheetOptions o;
  // The four vertical edges and three of the top square's: a spanning tree of the corners.
  o.cut_edges = {9, 10, 11, 12, 3, 4, 7};
  SheetReport report;
  const auto sheets = prepare_sheets(closed_box(20.0), o, &report);
  REQUIRE(sheets.size() == 1);
  CHECK(report.cut_edges == 7);
  CHECK(disk_test(sheets[0].mesh).is_disk);
  CHECK(loop_length(sheets[0].mesh, sheets[0].outer) == Approx(14 * 20.0));

  o.cut_edges = {99};
  CHECK_THROWS_WITH(prepare_sheets(closed_box(20.0), o), Contains("cut edge 99"));
}

// ---- flat blanks of prepared sheets against their exact developments ------------------------

namespace {

Flat developed_of(const Sheet& s, const Flat& developed) {
  Flat d = Flat::Zero(s.mesh.vertex_count(), 2);
  for (int v = 0; v < s.mesh.vertex_count(); ++v)
    if (s.source_vertex[v] >= 0) d.row(v) = developed.row(s.source_vertex[v]);
  return d;
}

// The other copy of each seam vertex (the vertex at the same 3D position).
std::vector<std::pair<int, int>> seam_twins(const Sheet& s) {
  std::vector<std::pair<int, int>> twins;
  for (int v : s.seams.at(0).vertices)
    for (int w = 0; w < s.mesh.vertex_count(); ++w)
      if (w != v && (s.mesh.V.row(w) - s.mesh.V.row(v)).norm() == 0.0) twins.push_back({v, w});
  return twins;
}

void check_holes_flatten_true(const HolePatch& c, HoleHandling holes, double filler_stiffness) {
  SheetOptions so;
  so.holes = holes;
  const auto sheets = prepare_sheets(c.mesh, so);
  REQUIRE(sheets.size() == 1);
  const Sheet& s = sheets[0];
  REQUIRE(s.holes.size() == 2);
  FlattenOptions fo;
  fo.filler_stiffness = filler_stiffness;
  const FlatResult r = flatten(s.mesh, fo);
  CHECK(r.converged);
  CHECK(r.distortion.flipped_triangles == 0);
  CHECK(r.distortion.strain_rms_percent < 0.01);
  const Flat truth = developed_of(s, c.developed);
  for (const auto& hole : s.holes)
    CHECK(widest(r.uv, hole) == Approx(widest(truth, hole)).margin(0.01));
  CHECK(widest(truth, s.holes[0]) == Approx(c.hole_diameter).margin(1e-9));
  CHECK(rigid_fit_error(s.source_vertex, r.uv, c.developed) < 0.01);
}

}  // namespace

TEST_CASE("filled holes do not distort a cylinder patch, even with full-stiffness filler",
          "[sheet][flatten]") {
  const HolePatch c = cylinder_patch();
  check_holes_flatten_true(c, HoleHandling::fill, FlattenOptions{}.filler_stiffness);
  // The faired patch continues the cylinder, so it is nearly developable itself: it passes at
  // the stiffness of real sheet too (a fan from the hole's centroid does not; see the bench).
  check_holes_flatten_true(c, HoleHandling::fill, 1.0);
  check_holes_flatten_true(c, HoleHandling::keep, 1.0);
}

TEST_CASE("filled holes do not distort a cone patch", "[sheet][flatten]") {
  const HolePatch c = hole_patch(60.0, 100.0, 60.0, on_cone(30.0 * kPi / 180.0));
  check_holes_flatten_true(c, HoleHandling::fill, FlattenOptions{}.filler_stiffness);
  check_holes_flatten_true(c, HoleHandling::fill, 1.0);
}

TEST_CASE("a closed tube flattens to a clean 2 pi R x L rectangle", "[sheet][flatten]") {
  const double R = 30.0, L = 80.0;
  const auto sheets = prepare_sheets(closed_tube(R, L, 96, 20));
  REQUIRE(sheets.size() == 1);
  const Sheet& s = sheets[0];
  const FlatResult r = flatten(s.mesh);
  CHECK(r.converged);
  CHECK(r.distortion.flipped_triangles == 0);
  const auto twins = seam_twins(s);
  REQUIRE(twins.size() == s.seams[0].vertices.size());
  // Width: every seam vertex lies 2 pi R from its twin, and the two seam sides are straight.
  const auto& first = s.seams[0].vertices.front();
  const auto& last = s.seams[0].vertices.back();
  const Eigen::RowVector2d axis = (r.uv.row(last) - r.uv.row(first)).normalized();
  for (const auto& [v, w] : twins) {
    CHECK((r.uv.row(v) - r.uv.row(w)).norm() == Approx(2 * kPi * R).epsilon(5e-4));
    const Eigen::RowVector2d off = r.uv.row(v) - r.uv.row(first);
    CHECK(std::abs(off.x() * axis.y() - off.y() * axis.x()) < 0.01);
  }
  CHECK((r.uv.row(last) - r.uv.row(first)).norm() == Approx(L).epsilon(5e-4));
}

TEST_CASE("a cone band flattens to an annular sector", "[sheet][flatten]") {
  const double r0 = 20.0, alpha = 40.0 * kPi / 180.0, slant = 30.0;
  const auto sheets = prepare_sheets(cone_band(r0, alpha, slant, 120, 12));
  REQUIRE(sheets.size() == 1);
  const Sheet& s = sheets[0];
  const FlatResult r = flatten(s.mesh);
  CHECK(r.converged);
  CHECK(r.distortion.flipped_triangles == 0);
  CHECK(r.distortion.strain_rms_percent < 0.05);
  // The sector spans 2 pi sin(alpha) between radii r0 / sin(alpha) and that plus the slant,
  // so a seam vertex at slant distance t from the small end lies 2 rho sin(pi sin alpha) from
  // its twin, rho = r0 / sin(alpha) + t. (The polygon of 120 chords is 0.01 % shorter.)
  const auto twins = seam_twins(s);
  REQUIRE(twins.size() == s.seams[0].vertices.size());
  for (const auto& [v, w] : twins) {
    const Eigen::Vector3d p = s.mesh.V.row(v);
    const double t = (p.head<2>().norm() - r0) / std::sin(alpha);
    const double rho = r0 / std::sin(alpha) + t;
    CHECK((r.uv.row(v) - r.uv.row(w)).norm() ==
          Approx(2 * rho * std::sin(kPi * std::sin(alpha))).epsilon(5e-4));
  }
}

TEST_CASE("a box cut along seven edges flattens into its six squares", "[sheet][flatten]") {
  SheetOptions o;
  o.cut_edges = {9, 10, 11, 12, 3, 4, 7};
  const auto sheets = prepare_sheets(closed_box(20.0), o);
  REQUIRE(sheets.size() == 1);
  const FlatResult r = flatten(sheets[0].mesh);
  CHECK(r.distortion.flipped_triangles == 0);
  CHECK(r.distortion.strain_max_percent < 1e-6);
  CHECK(r.distortion.area == Approx(0.0).margin(1e-9));
}

// ---- real parts -------------------------------------------------------------------------------

namespace {

// Coarse tessellation: these tests are about the sheet's topology, not about fine figures.
CadSheet load_coarse(const std::filesystem::path& path) {
  CadOptions o;
  o.chordal_deflection = 0.5;
  o.relative_deflection = 0.0;
  o.max_edge_length = 40.0;
  return load_sheet(path, o);
}

}  // namespace

TEST_CASE("real part: the t4 panel gives three sheets, its three holes in the large one",
          "[sheet][cad]") {
  const auto dir = cad_data_dir();
  if (!dir) return;
  const CadSheet part = load_coarse(*dir / "occt_t4_panel_sewn.stp");
  SheetReport report;
  const auto sheets = prepare_sheets(part.mesh, {}, &report);
  REQUIRE(sheets.size() == 3);  // the file's three open shells
  CHECK(report.holes == 3);
  CHECK(sheets[0].holes.size() == 3);
  for (const Sheet& s : sheets) CHECK(disk_test(s.mesh).is_disk);
  // Every hole boundary edge keeps its CAD edge tag through preparation.
  for (const auto& hole : sheets[0].holes) {
    std::set<std::pair<int, int>> tagged;
    for (const EdgeTag& e : sheets[0].mesh.edge_tags)
      tagged.insert({std::min(e.a, e.b), std::max(e.a, e.b)});
    for (size_t i = 0; i < hole.size(); ++i) {
      const int a = hole[i], b = hole[(i + 1) % hole.size()];
      CHECK(tagged.count({std::min(a, b), std::max(a, b)}) == 1);
    }
  }
  // The perforated panel flattens (it is doubly curved: the strain is real, not a defect).
  SheetOptions keep;
  keep.holes = HoleHandling::keep;
  for (const Sheet& s : prepare_sheets(part.mesh, keep)) {
    const FlatResult r = flatten(s.mesh);
    CHECK(r.converged);
    CHECK(r.distortion.flipped_triangles == 0);
  }
}

// BRepMesh folds the cone band's tessellation over itself at a few points next to its notch,
// whose edges lie up to 0.04 mm off the 1 mm band (their angles miss 360 degrees by more than
// 0.5 rad, which no chart can make flat): the blank is distorted there, and the warning says so.
TEST_CASE(
    "real part: the periodic cone band is cut along a generator, and its folds are warned about",
    "[sheet][flatten][cad]") {
  const auto dir = cad_data_dir();
  if (!dir) return;
  const CadSheet part = load_sheet(*dir / "occt_cone_band_face.stp");
  CHECK(part.folded_points >= 1);
  CHECK(part.folded_points <= 4);
  CHECK(std::any_of(part.warnings.begin(), part.warnings.end(), [](const std::string& w) {
    return w.find("inside the mesh have triangles") != std::string::npos &&
           w.find("far from 360 degrees") != std::string::npos;
  }));
  const auto sheets = prepare_sheets(part.mesh);
  REQUIRE(sheets.size() == 1);
  REQUIRE(sheets[0].seams.size() == 1);
  CHECK(sheets[0].holes.empty());
  CHECK(disk_test(sheets[0].mesh).is_disk);
  const FlatResult r = flatten(sheets[0].mesh);
  CHECK(r.distortion.flipped_triangles == 0);
}

TEST_CASE("real part: the two-face tube is cut along a face edge into a near-exact blank",
          "[sheet][flatten][cad]") {
  const auto dir = cad_data_dir();
  if (!dir) return;
  const CadSheet part = load_coarse(*dir / "occt_tube_offset_surf.igs");
  const auto sheets = prepare_sheets(part.mesh);
  REQUIRE(sheets.size() == 1);
  REQUIRE(sheets[0].seams.size() == 1);
  CHECK(sheets[0].seams[0].source == SeamSource::cad_edges);
  const FlatResult r = flatten(sheets[0].mesh);
  CHECK(r.converged);
  CHECK(r.distortion.flipped_triangles == 0);
  CHECK(r.distortion.strain_rms_percent < 0.1);
}

TEST_CASE("real part: the closed box of planar faces is refused with what to do", "[sheet][cad]") {
  const auto dir = cad_data_dir();
  if (!dir) return;
  const CadSheet part = load_coarse(*dir / "occt_planar_faces_with_holes.igs");
  CHECK_THROWS_WITH(prepare_sheets(part.mesh),
                    Contains("closed surface") && Contains("select only the faces"));
}
