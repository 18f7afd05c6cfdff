#include <catch2/catch.hpp>
#include <random>

#include "core/error.hpp"
#include "mesh/clean.hpp"
#include "mesh/topology.hpp"
#include "testing/mesh_shapes.hpp"

using namespace blankflat;
using blankflat::test::grid;
using blankflat::test::make_mesh;

namespace {

// Every triangle with its own three corners, each moved by less than `shake` mm: what an STL
// file gives.
TriMesh soup_of(const TriMesh& m, double shake, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-shake, shake);
  TriMesh s;
  s.V.resize(3 * m.triangle_count(), 3);
  s.F.resize(m.triangle_count(), 3);
  s.face_tags = m.face_tags;
  for (int t = 0; t < m.triangle_count(); ++t) {
    for (int k = 0; k < 3; ++k) {
      s.V.row(3 * t + k) = m.V.row(m.F(t, k)) + Eigen::RowVector3d(d(rng), d(rng), d(rng));
      s.F(t, k) = 3 * t + k;
    }
  }
  return s;
}

}  // namespace

TEST_CASE("clean: welding a shaken triangle soup gives the sheet back", "[clean]") {
  TriMesh m = grid(60, 40);
  for (int t = 0; t < m.triangle_count(); ++t) m.face_tags[t] = t / 7;
  // Copies of a corner shaken by up to 2.5e-5 mm per axis lie less than 8.7e-5 mm apart:
  // inside the default tolerance of 1e-4 mm; distinct corners are 1 mm apart.
  const TriMesh soup = soup_of(m, 2.5e-5, 3);
  const CleanResult r = clean_mesh(soup);
  CHECK(r.mesh.vertex_count() == m.vertex_count());
  CHECK(r.mesh.triangle_count() == m.triangle_count());
  CHECK(r.report.welded_vertices == soup.vertex_count() - m.vertex_count());
  CHECK(r.report.removed_triangles() == 0);
  CHECK(r.report.unreferenced_vertices == 0);
  CHECK(r.mesh.face_tags == m.face_tags);
  CHECK(disk_test(r.mesh).is_disk);
  // Each output vertex is within the shake of the grid vertex it stands for.
  for (int t = 0; t < m.triangle_count(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int v = r.mesh.F(t, k);
      CHECK(r.vertex_map[soup.F(t, k)] == v);
      CHECK((r.mesh.V.row(v) - m.V.row(m.F(t, k))).cwiseAbs().maxCoeff() <= 2.5e-5);
    }
  }
}

TEST_CASE("clean: welding matches a brute-force greedy merge", "[clean]") {
  // Clusters of points near cell corners of the hashing grid, where neighbour cells matter.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  const double tol = 0.01;
  std::vector<Eigen::Vector3d> p;
  for (int c = 0; c < 60; ++c) {
    const Eigen::Vector3d centre(std::round(d(rng) * 50) * tol, std::round(d(rng) * 50) * tol,
                                 std::round(d(rng) * 50) * tol);
    for (int i = 0; i < 8; ++i)
      p.push_back(centre + 0.9 * tol * Eigen::Vector3d(d(rng), d(rng), d(rng)));
  }
  std::shuffle(p.begin(), p.end(), rng);
  std::vector<Eigen::Vector3i> f;
  for (int i = 0; i + 2 < static_cast<int>(p.size()); i += 3) f.emplace_back(i, i + 1, i + 2);
  const TriMesh m = make_mesh(p, f);
  CleanOptions options;
  options.weld_tolerance = tol;
  options.degenerate_height = -1.0;
  options.remove_duplicates = false;
  options.remove_unreferenced = false;
  const CleanResult r = clean_mesh(m, options);
  // Each point joins the first kept point within tol, else is kept.
  std::vector<int> kept, expected(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    expected[i] = -1;
    for (size_t j = 0; j < kept.size() && expected[i] < 0; ++j) {
      if ((p[kept[j]] - p[i]).norm() <= tol) expected[i] = static_cast<int>(j);
    }
    if (expected[i] < 0) {
      expected[i] = static_cast<int>(kept.size());
      kept.push_back(static_cast<int>(i));
    }
  }
  REQUIRE(r.mesh.vertex_count() == static_cast<int>(kept.size()));
  CHECK(r.report.welded_vertices == static_cast<int>(p.size() - kept.size()));
  int mismatches = 0;
  for (size_t i = 0; i < p.size(); ++i)
    mismatches += r.vertex_map[static_cast<int>(i)] != expected[i];
  CHECK(mismatches == 0);
}

TEST_CASE("clean: the tolerance decides what welds", "[clean]") {
  const TriMesh m =
      make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2e-4, 0, 0}, {1, 1, 0}}, {{0, 1, 2}, {3, 4, 2}});
  CHECK(clean_mesh(m).report.welded_vertices == 0);  // 2e-4 apart, default 1e-4
  CleanOptions wide;
  wide.weld_tolerance = 1e-3;
  CHECK(clean_mesh(m, wide).report.welded_vertices == 1);
  // Exact welding still merges -0 with +0.
  const TriMesh z = make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-0.0, 0, -0.0}, {1, 1, 0}},
                              {{0, 1, 2}, {3, 4, 2}});
  CleanOptions exact;
  exact.weld_tolerance = 0.0;
  const CleanResult r = clean_mesh(z, exact);
  CHECK(r.report.welded_vertices == 1);
  CHECK(r.mesh.F(1, 0) == 0);
  CleanOptions bad;
  bad.weld_tolerance = -1.0;
  CHECK_THROWS_AS(clean_mesh(m, bad), Error);
}

TEST_CASE("clean: degenerate, duplicate triangles and unreferenced vertices go", "[clean]") {
  TriMesh m = make_mesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0}, {7, 7, 7}},
                        {{0, 1, 2},    // kept
                         {0, 2, 3},    // kept
                         {1, 1, 2},    // repeated index
                         {0, 1, 4},    // collinear: zero area
                         {2, 0, 1},    // duplicate of 0 (rotated)
                         {0, 3, 2}});  // duplicate of 1, reversed
  m.face_tags << 10, 11, 12, 13, 14, 15;
  m.curves.push_back({});
  m.edge_tags = {{0, 1, 0}, {3, 5, 0}, {3, 0, 0}};
  const CleanResult r = clean_mesh(m);
  CHECK(r.report.repeated_index_triangles == 1);
  CHECK(r.report.zero_area_triangles == 1);
  CHECK(r.report.duplicate_triangles == 2);
  CHECK(r.report.removed_triangles() == 4);
  CHECK(r.report.unreferenced_vertices == 2);  // 4 (only in the sliver) and 5
  CHECK(r.mesh.vertex_count() == 4);
  CHECK(r.mesh.F == m.F.topRows(2));
  CHECK(r.mesh.face_tags == Eigen::Vector2i(10, 11));
  CHECK(r.triangle_source == Eigen::Vector2i(0, 1));
  CHECK(r.vertex_map[4] == -1);
  CHECK(r.vertex_map[5] == -1);
  REQUIRE(r.mesh.edge_tags.size() == 2);  // {3, 5} lost its end
  CHECK(r.report.dropped_edge_tags == 1);
  CHECK(r.mesh.curves.size() == 1);

  CleanOptions keep;
  keep.remove_unreferenced = false;
  keep.remove_duplicates = false;
  keep.degenerate_height = -1.0;
  const CleanResult k = clean_mesh(m, keep);
  CHECK(k.mesh.vertex_count() == 6);
  CHECK(k.mesh.triangle_count() == 5);  // only the repeated-index triangle goes
  CHECK(k.report.unreferenced_vertices == 0);
}

TEST_CASE("clean: welding renumbers face and edge tags with the vertices", "[clean]") {
  // Two triangles stored apart that share an edge once welded; the tag on the shared edge's
  // second copy must point at the welded vertices.
  TriMesh m = make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}},
                        {{0, 1, 2}, {3, 4, 5}});
  m.face_tags << 4, 9;
  m.curves.push_back({});
  m.edge_tags = {{3, 4, 0}, {3, 5, 0}};
  const CleanResult r = clean_mesh(m);
  CHECK(r.mesh.vertex_count() == 4);
  CHECK(r.mesh.F.row(1) == Eigen::RowVector3i(1, 3, 2));
  CHECK(r.mesh.face_tags == Eigen::Vector2i(4, 9));
  REQUIRE(r.mesh.edge_tags.size() == 2);
  CHECK(r.mesh.edge_tags[0].a == 1);
  CHECK(r.mesh.edge_tags[0].b == 3);
  CHECK(r.mesh.edge_tags[1].a == 1);
  CHECK(r.mesh.edge_tags[1].b == 2);
  CHECK(analyze_topology(r.mesh).boundary_loops.size() == 1);
}
