#pragma once
// Topology queries on a TriMesh: components, boundary loops, manifoldness, orientation, disks.
//
// Every query works on the index structure only (positions matter just for loop lengths).
// Edges are unordered vertex pairs; an edge "use" is one triangle side on it. A triangle side
// whose two ends are the same vertex (a triangle with a repeated index) is not an edge and is
// ignored; mesh/clean.hpp removes such triangles. Every function throws std::out_of_range
// (a programming error, not a user error) when F refers to a vertex outside V.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "core/trimesh.hpp"

namespace blankflat {

/// Edges used by exactly one triangle, chained into closed loops of vertex indices. Each loop
/// runs the way its triangles do (the sheet lies on the left of the loop, seen from the front),
/// so in a flat pattern with counter-clockwise triangles the outer loop is counter-clockwise
/// and hole loops are clockwise. Where a vertex has more than two boundary edges the loops are
/// split there, so every boundary edge is in exactly one loop.
///
/// Loops are split at such a vertex by following the triangle fan around it, so two sheets
/// touching at one corner give two loops. Where the triangles around a loop disagree on their
/// orientation, the loop still follows the boundary and takes the edges whichever way it
/// meets them. Only next to non-manifold edges can a chain of boundary edges fail to close; it
/// is then returned open (first vertex != successor of last), and
/// TopologyReport::open_boundary_chains lists it.
std::vector<std::vector<int>> boundary_loops(const TriMesh& mesh);

/// Connected components through shared edges: per-triangle component id in [0, count).
/// Ids are numbered in order of each component's first triangle.
Eigen::VectorXi triangle_components(const TriMesh& mesh, int* count = nullptr);

/// An edge used by three or more triangles (a fin, or sheets glued along an edge).
struct NonManifoldEdge {
  int a = -1, b = -1;          ///< vertex indices, a < b
  std::vector<int> triangles;  ///< every triangle using the edge, ascending
};

/// Edges used by three or more triangles, ordered by (a, b).
std::vector<NonManifoldEdge> non_manifold_edges(const TriMesh& mesh);

/// Vertices whose triangles do not form a single fan (a disk or half-disk around the vertex):
/// bowtie vertices where sheets touch at a point, and vertices on non-manifold edges.
/// Ascending.
std::vector<int> non_manifold_vertices(const TriMesh& mesh);

/// Euler characteristic V - E + F, with V counting only vertices some triangle uses (so
/// unreferenced vertices do not change it). A disk has 1, an annulus or tube 0, a sphere 2.
int euler_characteristic(const TriMesh& mesh);

/// An edge shared by exactly two triangles that both run it the same way (a -> b), so one of
/// them is flipped relative to the other.
struct OrientationConflict {
  int a = -1, b = -1;           ///< the edge as both triangles run it
  int first = -1, second = -1;  ///< the two triangles, first < second
};

/// Edges of two triangles traversed the same way by both, ordered by (min(a,b), max(a,b)).
/// Edges with three or more triangles are not judged (see non_manifold_edges).
std::vector<OrientationConflict> orientation_conflicts(const TriMesh& mesh);

/// Why a mesh is not a topological disk (the first reason found, in this order).
enum class DiskDefect {
  none,                      ///< it is a disk
  empty,                     ///< no triangles
  several_components,        ///< more than one edge-connected component
  non_manifold,              ///< non-manifold edges or vertices
  inconsistent_orientation,  ///< orientation conflicts (possibly non-orientable)
  closed,                    ///< no boundary at all (a closed surface)
  several_boundaries,        ///< more than one boundary loop: holes, or a tube
  handles,                   ///< one boundary but Euler characteristic < 1
};

/// Verdict of the disk test with a one-line explanation (for an Error message or a report).
struct DiskTest {
  bool is_disk = false;
  DiskDefect defect = DiskDefect::empty;
  std::string explanation;
};

/// Everything above in one pass, for a caller that wants to act on it: which triangles form
/// which component, which loops bound the mesh, which edges and vertices are non-manifold,
/// which edges disagree on orientation and which triangles to flip to repair it.
struct TopologyReport {
  int vertex_count = 0;             ///< rows of V
  int referenced_vertex_count = 0;  ///< vertices used by some triangle
  int edge_count = 0;
  int triangle_count = 0;
  int euler_characteristic = 0;

  int component_count = 0;
  Eigen::VectorXi triangle_component;  ///< as triangle_components()

  std::vector<std::vector<int>> boundary_loops;  ///< as boundary_loops()
  std::vector<double> boundary_loop_lengths;     ///< mm, one per loop
  std::vector<int> open_boundary_chains;         ///< indices into boundary_loops of open chains

  std::vector<NonManifoldEdge> non_manifold_edges;
  std::vector<int> non_manifold_vertices;
  std::vector<int> unreferenced_vertices;  ///< ascending

  std::vector<OrientationConflict> orientation_conflicts;
  /// False when some component cannot be oriented consistently at all (a Moebius strip).
  bool orientable = true;
  /// When orientable: flipping these triangles (reversing their index order) removes every
  /// orientation conflict; per component the side with less area is chosen. Ascending.
  std::vector<int> triangles_to_flip;

  DiskTest disk;
};

/// Runs every query above over shared edge data.
TopologyReport analyze_topology(const TriMesh& mesh);

/// The disk test alone: one component, manifold, consistently oriented, one boundary loop and
/// Euler characteristic 1.
DiskTest disk_test(const TriMesh& mesh);

/// Makes the triangles of every edge-connected component agree in orientation, flipping per
/// component the side with less area (TopologyReport::triangles_to_flip). Returns how many
/// triangles were flipped. A component that cannot be oriented (a Moebius band) leaves the
/// mesh as it is and sets *orientable to false.
int orient_consistently(TriMesh& mesh, bool* orientable = nullptr);

}  // namespace blankflat
