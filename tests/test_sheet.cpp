// Sheet preparation: components, gaps, hole classification and filling, seams, refusals.
// Every mesh here is built from an exact development (a planar domain wrapped onto a
// cylinder or cone, or a grid on a surface of revolution), so the expected loops, shapes and
// blanks are known without the code under test.

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "mesh/error.hpp"
#include "mesh/sheet.hpp"
#include "mesh/topology.hpp"

using namespace blankflat;
using Catch::Matchers::Contains;

namespace {

constexpr double kPi = std::numbers::pi;

// ---- builders -------------------------------------------------------------------------------

using Poly = std::vector<Eigen::Vector2d>;

struct Planar {
  std::vector<Eigen::Vector2d> uv;
  std::vector<std::array<int, 3>> F;
};

Poly circle(Eigen::Vector2d c, double r, int n, bool clockwise = false) {
  Poly p;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * i / n * (clockwise ? -1.0 : 1.0);
    p.push_back(c + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return p;
}

// A slot (stadium) of length `len` between its end centres' outer ends, width 2r, along u.
Poly slot(Eigen::Vector2d c, double len, double r, int n_end) {
  Poly p;
  const double half = len / 2.0 - r;
  for (int i = 0; i <= n_end; ++i) {
    const double a = -kPi / 2 + kPi * i / n_end;
    p.push_back(c + Eigen::Vector2d(half + r * std::cos(a), r * std::sin(a)));
  }
  for (int i = 0; i <= n_end; ++i) {
    const double a = kPi / 2 + kPi * i / n_end;
    p.push_back(c + Eigen::Vector2d(-half + r * std::cos(a), r * std::sin(a)));
  }
  return p;
}

Poly rectangle(double w, double h, int nu, int nv) {
  Poly p;
  for (int i = 0; i < nu; ++i) p.push_back({w * i / nu, 0});
  for (int i = 0; i < nv; ++i) p.push_back({w, h * i / nv});
  for (int i = nu; i > 0; --i) p.push_back({w * i / nu, h});
  for (int i = nv; i > 0; --i) p.push_back({0, h * i / nv});
  return p;
}

// Constrained Delaunay mesh of a domain (first polygon the outside) with size bound h; the
// polygons' vertices are all kept and the holes are empty.
Planar mesh_domain(const std::vector<Poly>& polys, const std::vector<Eigen::Vector2d>& hole_seeds, double h) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Tds = CGAL::Triangulation_data_structure_2<CGAL::Delaunay_mesh_vertex_base_2<K>,
                                                   CGAL::Delaunay_mesh_face_base_2<K>>;
  using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds>;
  using Criteria = CGAL::Delaunay_mesh_size_criteria_2<CDT>;
  CDT cdt;
  for (const Poly& p : polys)
    for (size_t i = 0; i < p.size(); ++i) {
      const auto& a = p[i];
      const auto& b = p[(i + 1) % p.size()];
      cdt.insert_constraint(K::Point_2(a.x(), a.y()), K::Point_2(b.x(), b.y()));
    }
  std::vector<K::Point_2> seeds;
  for (const auto& s : hole_seeds) seeds.emplace_back(s.x(), s.y());
  CGAL::refine_Delaunay_mesh_2(cdt, seeds.begin(), seeds.end(), Criteria(0.125, h));
  Planar out;
  std::map<CDT::Vertex_handle, int> index;
  for (auto v : cdt.finite_vertex_handles()) {
    index[v] = static_cast<int>(out.uv.size());
    out.uv.push_back({v->point().x(), v->point().y()});
  }
  for (auto f : cdt.finite_face_handles())
    if (f->is_in_domain()) out.F.push_back({index[f->vertex(0)], index[f->vertex(1)], index[f->vertex(2)]});
  return out;
}

template <class Map>
TriMesh embed(const Planar& p, Map map) {
  TriMesh m;
  // Drop vertices no triangle uses (inside the holes, if the mesher left any there).
  std::vector<int> used(p.uv.size(), -1);
  int n = 0;
  for (const auto& t : p.F)
    for (int v : t)
      if (used[v] < 0) used[v] = n++;
  m.V.resize(n, 3);
  for (size_t v = 0; v < p.uv.size(); ++v)
    if (used[v] >= 0) m.V.row(used[v]) = map(p.uv[v]).transpose();
  m.F.resize(static_cast<int>(p.F.size()), 3);
  for (size_t f = 0; f < p.F.size(); ++f)
    for (int k = 0; k < 3; ++k) m.F(static_cast<int>(f), k) = used[p.F[f][k]];
  m.face_tags = Eigen::VectorXi::Zero(m.triangle_count());
  return m;
}

// Cylinder of radius R around z: developed u = R theta, v = z; normals point outwards.
auto on_cylinder(double R) {
  return [R](const Eigen::Vector2d& uv) {
    return Eigen::Vector3d(R * std::cos(uv.x() / R), R * std::sin(uv.x() / R), uv.y());
  };
}

struct CylinderPatch {
  TriMesh mesh;
  double R = 50.0;
  Eigen::Vector2d hole_centre{35.0, 30.0};
  double hole_diameter = 10.0;
  Eigen::Vector2d slot_centre{75.0, 30.0};
};

CylinderPatch cylinder_patch_with_holes() {
  CylinderPatch c;
  const double width = c.R * 2.0 * kPi / 3.0;  // 120 degrees
  const Poly outer = rectangle(width, 60.0, 40, 24);
  const Poly hole = circle(c.hole_centre, c.hole_diameter / 2, 48, true);
  Poly sl = slot(c.slot_centre, 20.0, 3.0, 12);
  std::reverse(sl.begin(), sl.end());
  const Planar p = mesh_domain({outer, hole, sl}, {c.hole_centre, c.slot_centre}, 2.5);
  c.mesh = embed(p, on_cylinder(c.R));
  return c;
}

// Closed tube: n_theta columns around, rows every L / n_z; odd rows turned by half a column so
// that no chain of mesh edges runs along a generator (a seam over edges would zig-zag).
TriMesh closed_tube(double R, double L, int n_theta, int n_z) {
  TriMesh m;
  m.V.resize(n_theta * (n_z + 1), 3);
  for (int j = 0; j <= n_z; ++j)
    for (int i = 0; i < n_theta; ++i) {
      const double a = 2.0 * kPi * (i + 0.5 * (j % 2)) / n_theta;
      m.V.row(j * n_theta + i) << R * std::cos(a), R * std::sin(a), L * j / n_z;
    }
  std::vector<std::array<int, 3>> F;
  for (int j = 0; j < n_z; ++j)
    for (int i = 0; i < n_theta; ++i) {
      const int i1 = (i + 1) % n_theta;
      const int a = j * n_theta + i, b = j * n_theta + i1;
      const int c = (j + 1) * n_theta + i, d = (j + 1) * n_theta + i1;
      if (j % 2 == 0) {  // upper row sits half a column ahead
        F.push_back({a, b, c});
        F.push_back({b, d, c});
      } else {
        F.push_back({a, d, c});
        F.push_back({a, b, d});
      }
    }
  m.F.resize(static_cast<int>(F.size()), 3);
  for (size_t f = 0; f < F.size(); ++f) m.F.row(static_cast<int>(f)) << F[f][0], F[f][1], F[f][2];
  m.face_tags = Eigen::VectorXi::Zero(m.triangle_count());
  return m;
}

// Cone band: small-end radius r0, half-angle alpha (between axis and surface), slant length s.
TriMesh cone_band(double r0, double alpha, double s, int n_theta, int n_s) {
  TriMesh m;
  m.V.resize(n_theta * (n_s + 1), 3);
  for (int j = 0; j <= n_s; ++j)
    for (int i = 0; i < n_theta; ++i) {
      const double a = 2.0 * kPi * i / n_theta;
      const double t = s * j / n_s;
      const double r = r0 + t * std::sin(alpha);
      m.V.row(j * n_theta + i) << r * std::cos(a), r * std::sin(a), t * std::cos(alpha);
    }
  m.F.resize(2 * n_theta * n_s, 3);
  int f = 0;
  for (int j = 0; j < n_s; ++j)
    for (int i = 0; i < n_theta; ++i) {
      const int i1 = (i + 1) % n_theta;
      const int a = j * n_theta + i, b = j * n_theta + i1;
      const int c = (j + 1) * n_theta + i, d = (j + 1) * n_theta + i1;
      // Outward normals: (theta, slant) order is counter-clockwise seen from outside.
      m.F.row(f++) << a, b, d;
      m.F.row(f++) << a, d, c;
    }
  m.face_tags = Eigen::VectorXi::Zero(m.triangle_count());
  return m;
}

// Flat grid of nx x ny squares of size h at `origin` in the plane z = 0.
TriMesh flat_grid(Eigen::Vector3d origin, int nx, int ny, double hx, double hy) {
  TriMesh m;
  m.V.resize((nx + 1) * (ny + 1), 3);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.V.row(j * (nx + 1) + i) = (origin + Eigen::Vector3d(i * hx, j * hy, 0)).transpose();
  m.F.resize(2 * nx * ny, 3);
  int f = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      m.F.row(f++) << a, b, d;
      m.F.row(f++) << a, d, c;
    }
  m.face_tags = Eigen::VectorXi::Zero(m.triangle_count());
  return m;
}

TriMesh concat(const TriMesh& a, const TriMesh& b) {
  TriMesh m;
  m.V.resize(a.vertex_count() + b.vertex_count(), 3);
  m.V << a.V, b.V;
  m.F.resize(a.triangle_count() + b.triangle_count(), 3);
  m.F << a.F, (b.F.array() + a.vertex_count()).matrix();
  m.face_tags.resize(m.triangle_count());
  m.face_tags << a.face_tags, b.face_tags;
  return m;
}

// Unit cube [0,a]^3, two triangles per face, outward normals; the 12 cube edges are tagged as
// CAD edges 1..12 (lines).
TriMesh closed_box(double a) {
  TriMesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.V.row(i) << a * (i & 1), a * ((i >> 1) & 1), a * ((i >> 2) & 1);
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  m.F.resize(12, 3);
  m.face_tags.resize(12);
  for (int q = 0; q < 6; ++q) {
    m.F.row(2 * q) << quads[q][0], quads[q][1], quads[q][2];
    m.F.row(2 * q + 1) << quads[q][0], quads[q][2], quads[q][3];
    m.face_tags[2 * q] = m.face_tags[2 * q + 1] = q;
  }
  const int edges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3}, {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (int e = 0; e < 12; ++e) {
    CadCurve c;
    c.cad_edge = e + 1;
    c.kind = CurveKind::line;
    m.curves.push_back(c);
    m.edge_tags.push_back({edges[e][0], edges[e][1], e});
  }
  return m;
}

double loop_length(const TriMesh& m, const std::vector<int>& loop) {
  double len = 0;
  for (size_t i = 0; i < loop.size(); ++i) len += (m.V.row(loop[(i + 1) % loop.size()]) - m.V.row(loop[i])).norm();
  return len;
}

int real_triangles(const TriMesh& m) {
  int n = 0;
  for (int f = 0; f < m.triangle_count(); ++f) n += m.face_tags[f] != kFillerTag;
  return n;
}

// ---- tests ------------------------------------------------------------------------------------

}  // namespace

TEST_CASE("cylinder patch: one outer contour, a round hole and a slot, filled by a faired patch", "[sheet]") {
  const CylinderPatch c = cylinder_patch_with_holes();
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
  const double perimeter = 2.0 * (2.0 * kPi / 3.0 * c.R + 60.0);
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
  CHECK(lengths[1] == Approx(2 * 14.0 + 2 * kPi * 3.0).epsilon(2e-3));

  // The faired filler continues the cylinder: its vertices stay within 0.02 mm of it.
  double worst = 0.0;
  for (int v = 0; v < s.mesh.vertex_count(); ++v)
    if (s.source_vertex[v] < 0) worst = std::max(worst, std::abs(s.mesh.V.row(v).head<2>().norm() - c.R));
  CHECK(worst < 0.02);
}

TEST_CASE("cylinder patch with HoleHandling::keep stays perforated", "[sheet]") {
  const CylinderPatch c = cylinder_patch_with_holes();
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
  const Planar p = mesh_domain({circle({0, 0}, 40, 96), circle({0, 0}, 10, 48, true)}, {{0, 0}}, 4.0);
  // Tilted plane: the rule must not depend on the sheet's placement.
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const TriMesh washer = embed(p, [&](const Eigen::Vector2d& uv) { return Eigen::Vector3d(rot * Eigen::Vector3d(uv.x(), uv.y(), 5)); });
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
      a += 0.5 * (m.V.row(m.F(f, 1)) - m.V.row(m.F(f, 0))).cross(m.V.row(m.F(f, 2)) - m.V.row(m.F(f, 0))).norm();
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

TEST_CASE("a sliver gap between two faces is stitched; a degenerate triangle is dropped", "[sheet]") {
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
  CHECK_THROWS_WITH(prepare_sheets(closed_box(20.0)),
                    Contains("closed surface") && Contains("select only the faces") && Contains("cut"));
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
