#include <algorithm>
#include <catch2/catch.hpp>
#include <map>
#include <set>

#include "mesh/topology.hpp"
#include "testing/mesh_shapes.hpp"

using namespace blankflat;
using blankflat::test::grid;
using blankflat::test::make_mesh;
using blankflat::test::ring;
using blankflat::test::signed_area_xy;

namespace {

// Every boundary edge (as an unordered pair) from the definition: sides used exactly once.
std::multiset<std::pair<int, int>> boundary_edges_by_count(const TriMesh& m) {
  std::map<std::pair<int, int>, int> uses;
  for (int t = 0; t < m.triangle_count(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int a = m.F(t, k), b = m.F(t, (k + 1) % 3);
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  }
  std::multiset<std::pair<int, int>> result;
  for (const auto& [e, n] : uses) {
    if (n == 1) result.insert(e);
  }
  return result;
}

// The edges of the loops; the chains listed in `open` do not wrap around.
std::multiset<std::pair<int, int>> loop_edges(const std::vector<std::vector<int>>& loops,
                                              const std::vector<int>& open = {}) {
  std::multiset<std::pair<int, int>> result;
  for (size_t l = 0; l < loops.size(); ++l) {
    const auto& loop = loops[l];
    const bool wraps = std::find(open.begin(), open.end(), static_cast<int>(l)) == open.end();
    for (size_t i = 0; i + (wraps ? 0 : 1) < loop.size(); ++i) {
      const int a = loop[i], b = loop[(i + 1) % loop.size()];
      result.insert({std::min(a, b), std::max(a, b)});
    }
  }
  return result;
}

// True when the directed edge a -> b is a side of some triangle.
bool runs(const TriMesh& m, int a, int b) {
  for (int t = 0; t < m.triangle_count(); ++t) {
    for (int k = 0; k < 3; ++k) {
      if (m.F(t, k) == a && m.F(t, (k + 1) % 3) == b) return true;
    }
  }
  return false;
}

}  // namespace

TEST_CASE("topology: a square grid is a disk with one counter-clockwise loop", "[topology]") {
  const TriMesh m = grid(4, 3);
  const TopologyReport r = analyze_topology(m);
  CHECK(r.disk.is_disk);
  CHECK(r.disk.defect == DiskDefect::none);
  CHECK(r.euler_characteristic == 1);
  CHECK(r.component_count == 1);
  CHECK(r.edge_count == 4 * 4 + 5 * 3 + 12);  // horizontal, vertical, diagonal
  REQUIRE(r.boundary_loops.size() == 1);
  CHECK(r.boundary_loops[0].size() == 14u);
  CHECK(r.boundary_loop_lengths[0] == Approx(14.0));
  CHECK(signed_area_xy(m, r.boundary_loops[0]) == Approx(12.0));
  CHECK(loop_edges(r.boundary_loops) == boundary_edges_by_count(m));
  for (size_t i = 0; i < r.boundary_loops[0].size(); ++i) {
    const auto& loop = r.boundary_loops[0];
    CHECK(runs(m, loop[i], loop[(i + 1) % loop.size()]));
  }
  CHECK(r.non_manifold_edges.empty());
  CHECK(r.non_manifold_vertices.empty());
  CHECK(r.orientation_conflicts.empty());
  CHECK(r.triangles_to_flip.empty());
  CHECK(r.open_boundary_chains.empty());
  CHECK(boundary_loops(m) == r.boundary_loops);
  CHECK(disk_test(m).is_disk);
}

TEST_CASE("topology: an annulus has an outer CCW and an inner CW loop", "[topology]") {
  const int around = 24;
  const TriMesh m = ring(around, 3, 1.0, 2.0);
  const TopologyReport r = analyze_topology(m);
  CHECK(r.euler_characteristic == 0);
  CHECK(r.component_count == 1);
  REQUIRE(r.boundary_loops.size() == 2);
  std::vector<double> areas;
  for (const auto& loop : r.boundary_loops) {
    CHECK(loop.size() == static_cast<size_t>(around));
    areas.push_back(signed_area_xy(m, loop));
  }
  std::sort(areas.begin(), areas.end());
  // Regular 24-gons of radius 1 (inner, clockwise) and 2 (outer, counter-clockwise).
  const double unit = 0.5 * around * std::sin(2.0 * M_PI / around);
  CHECK(areas[0] == Approx(-unit));
  CHECK(areas[1] == Approx(4.0 * unit));
  CHECK(loop_edges(r.boundary_loops) == boundary_edges_by_count(m));
  CHECK_FALSE(r.disk.is_disk);
  CHECK(r.disk.defect == DiskDefect::several_boundaries);
}

TEST_CASE("topology: a cylinder tube has two loops and Euler characteristic 0", "[topology]") {
  const TriMesh m = ring(16, 5, 0.0, 10.0, true, 30.0);
  const TopologyReport r = analyze_topology(m);
  CHECK(r.euler_characteristic == 0);
  REQUIRE(r.boundary_loops.size() == 2);
  for (const auto& loop : r.boundary_loops) {
    // Each loop is one rim: all its vertices at one height.
    const double z = m.V(loop[0], 2);
    for (int v : loop) CHECK(m.V(v, 2) == z);
  }
  const double rim = 16 * 2.0 * 10.0 * std::sin(M_PI / 16);
  CHECK(r.boundary_loop_lengths[0] == Approx(rim));
  CHECK(r.boundary_loop_lengths[1] == Approx(rim));
  CHECK(r.orientation_conflicts.empty());
  CHECK(r.disk.defect == DiskDefect::several_boundaries);
}

TEST_CASE("topology: three triangles on one edge are a non-manifold fan", "[topology]") {
  const TriMesh m = make_mesh({{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}},
                              {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  const TopologyReport r = analyze_topology(m);
  REQUIRE(r.non_manifold_edges.size() == 1);
  CHECK(r.non_manifold_edges[0].a == 0);
  CHECK(r.non_manifold_edges[0].b == 1);
  CHECK(r.non_manifold_edges[0].triangles == std::vector<int>{0, 1, 2});
  CHECK(r.non_manifold_vertices == std::vector<int>{0, 1});
  CHECK(r.component_count == 1);
  CHECK(r.euler_characteristic == 5 - 7 + 3);
  CHECK(r.disk.defect == DiskDefect::non_manifold);
  // The six fin sides are boundary edges; each is in exactly one chain. Vertices 0 and 1
  // each end three of them, so some chain cannot close.
  CHECK_FALSE(r.open_boundary_chains.empty());
  CHECK(loop_edges(r.boundary_loops, r.open_boundary_chains) == boundary_edges_by_count(m));
  CHECK(non_manifold_edges(m).size() == 1);
}

TEST_CASE("topology: two triangles touching at a vertex make a bowtie", "[topology]") {
  const TriMesh m =
      make_mesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {0, 3, 4}});
  const TopologyReport r = analyze_topology(m);
  CHECK(r.non_manifold_edges.empty());
  CHECK(r.non_manifold_vertices == std::vector<int>{0});
  CHECK(non_manifold_vertices(m) == std::vector<int>{0});
  CHECK(r.component_count == 2);  // components join through edges, not vertices
  // The loops are split at the shared vertex: one triangle each.
  REQUIRE(r.boundary_loops.size() == 2);
  for (const auto& loop : r.boundary_loops) CHECK(loop.size() == 3u);
  CHECK(r.open_boundary_chains.empty());
}

TEST_CASE("topology: two separate grids are two components", "[topology]") {
  TriMesh a = grid(2, 2);
  const TriMesh b = grid(3, 1);
  TriMesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, (b.V.rowwise() + Eigen::RowVector3d(10, 0, 0));
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  int count = 0;
  const Eigen::VectorXi id = triangle_components(m, &count);
  CHECK(count == 2);
  for (int t = 0; t < m.triangle_count(); ++t) CHECK(id[t] == (t < a.triangle_count() ? 0 : 1));
  CHECK(boundary_loops(m).size() == 2);
  CHECK(euler_characteristic(m) == 2);
  CHECK(disk_test(m).defect == DiskDefect::several_components);
}

TEST_CASE("topology: a flipped triangle is found and can be repaired", "[topology]") {
  TriMesh m = grid(3, 3);
  const int flipped = 9;  // the middle cell's upper triangle: all three edges shared
  std::swap(m.F(flipped, 1), m.F(flipped, 2));
  const TopologyReport r = analyze_topology(m);
  REQUIRE(r.orientation_conflicts.size() == 3);
  for (const auto& c : r.orientation_conflicts) {
    CHECK((c.first == flipped || c.second == flipped));
    // Both triangles really run the reported edge a -> b.
    for (int t : {c.first, c.second}) {
      bool found = false;
      for (int k = 0; k < 3; ++k) found |= m.F(t, k) == c.a && m.F(t, (k + 1) % 3) == c.b;
      CHECK(found);
    }
  }
  CHECK(orientation_conflicts(m).size() == 3);
  CHECK(r.orientable);
  CHECK(r.triangles_to_flip == std::vector<int>{flipped});
  CHECK(r.disk.defect == DiskDefect::inconsistent_orientation);
  CHECK(r.non_manifold_vertices.empty());  // orientation does not split fans
  // Flipping what the report names gives a disk again.
  for (int t : r.triangles_to_flip) std::swap(m.F(t, 1), m.F(t, 2));
  CHECK(disk_test(m).is_disk);
}

TEST_CASE("topology: a flipped boundary triangle still gives one closed loop", "[topology]") {
  TriMesh m = grid(3, 1);
  std::swap(m.F(0, 1), m.F(0, 2));
  const auto loops = boundary_loops(m);
  REQUIRE(loops.size() == 1);
  CHECK(loops[0].size() == 8u);
  CHECK(loop_edges(loops) == boundary_edges_by_count(m));
}

TEST_CASE("topology: a Moebius strip is not orientable", "[topology]") {
  // A strip of n quads whose ends are glued with a half twist.
  const int n = 8;
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    p.emplace_back(std::cos(a), std::sin(a), -0.2);
    p.emplace_back(std::cos(a), std::sin(a), 0.2);
  }
  std::vector<Eigen::Vector3i> f;
  for (int i = 0; i < n; ++i) {
    const int b0 = 2 * i, t0 = 2 * i + 1;
    const bool last = i == n - 1;
    const int b1 = last ? 1 : 2 * i + 2, t1 = last ? 0 : 2 * i + 3;  // the twist
    f.emplace_back(b0, b1, t1);
    f.emplace_back(b0, t1, t0);
  }
  const TopologyReport r = analyze_topology(make_mesh(p, f));
  CHECK_FALSE(r.orientable);
  CHECK(r.triangles_to_flip.empty());
  CHECK_FALSE(r.orientation_conflicts.empty());
  CHECK(r.euler_characteristic == 0);
  CHECK(r.boundary_loops.size() == 1);  // the Moebius strip has a single boundary curve
  CHECK(r.boundary_loops[0].size() == static_cast<size_t>(2 * n));
}

TEST_CASE("topology: closed surfaces and handles are not disks", "[topology]") {
  // Octahedron: closed, Euler characteristic 2.
  const TriMesh octa = make_mesh(
      {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}},
      {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}});
  const TopologyReport closed = analyze_topology(octa);
  CHECK(closed.euler_characteristic == 2);
  CHECK(closed.boundary_loops.empty());
  CHECK(closed.orientation_conflicts.empty());
  CHECK(closed.disk.defect == DiskDefect::closed);

  // A torus (grid with both directions wrapped) with one triangle removed: one boundary loop,
  // Euler characteristic -1.
  const int nu = 6, nv = 5;
  std::vector<Eigen::Vector3d> p;
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      p.emplace_back((3 + std::cos(v)) * std::cos(u), (3 + std::cos(v)) * std::sin(u), std::sin(v));
    }
  }
  std::vector<Eigen::Vector3i> f;
  auto at = [&](int i, int j) { return (j % nv) * nu + i % nu; };
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      f.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      f.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
  CHECK(euler_characteristic(make_mesh(p, f)) == 0);
  f.pop_back();
  const TopologyReport torus = analyze_topology(make_mesh(p, f));
  CHECK(torus.euler_characteristic == -1);
  CHECK(torus.boundary_loops.size() == 1);
  CHECK(torus.disk.defect == DiskDefect::handles);
}

TEST_CASE("topology: unreferenced vertices and empty meshes", "[topology]") {
  TriMesh m = grid(1, 1);
  m.V.conservativeResize(5, 3);
  m.V.row(4) << 9, 9, 9;
  const TopologyReport r = analyze_topology(m);
  CHECK(r.unreferenced_vertices == std::vector<int>{4});
  CHECK(r.referenced_vertex_count == 4);
  CHECK(r.euler_characteristic == 1);
  CHECK(r.disk.is_disk);

  const TopologyReport empty = analyze_topology(TriMesh{});
  CHECK(empty.disk.defect == DiskDefect::empty);
  CHECK(empty.boundary_loops.empty());

  m.F(0, 0) = 7;
  CHECK_THROWS_AS(analyze_topology(m), std::out_of_range);
}
