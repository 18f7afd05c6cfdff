#pragma once
// The working mesh of sheet preparation (used by sheet.cpp, holes.cpp and seams.cpp only).
// Growable arrays plus a map of tagged edges, so that edges can be split and vertices
// duplicated while every CAD edge tag and the link back to the input vertices are kept.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "core/edge_key.hpp"
#include "core/trimesh.hpp"

namespace blankflat::sheet_detail {

using EdgeSet = std::unordered_set<EdgeKey>;

struct SheetWork {
  std::vector<Eigen::Vector3d> V;
  std::vector<int> source;  ///< per vertex: its index in the input mesh, -1 when inserted
  std::vector<std::array<int, 3>> F;
  std::vector<int> face_tag;
  std::unordered_map<EdgeKey, int> edge_curve;  ///< tagged edge -> index into curves
  std::vector<CadCurve> curves;
  std::vector<FaceChart> charts;  ///< carried through unchanged (face tags survive every step)

  static SheetWork from_mesh(const TriMesh& mesh);
  /// The mesh as a TriMesh; edge tags are emitted for tagged edges that some triangle uses.
  TriMesh to_mesh() const;
  int add_vertex(const Eigen::Vector3d& p, int src = -1);
  int vertex_count() const { return static_cast<int>(V.size()); }
  int face_count() const { return static_cast<int>(F.size()); }
  /// Keeps the triangles with keep[f] true and the vertices they use (renumbered in order).
  SheetWork subset(const std::vector<char>& keep) const;
};

/// The triangles on one undirected edge: how many, and the first two of them (an edge with
/// more is non-manifold; which of its triangles are kept then does not matter).
class EdgeUse {
 public:
  void add(int f) {
    if (count_ < 2) face_[count_] = f;
    ++count_;
  }
  size_t size() const { return static_cast<size_t>(count_); }
  int operator[](int i) const { return face_[i]; }
  int front() const { return face_[0]; }
  const int* begin() const { return face_; }
  const int* end() const { return face_ + (count_ < 2 ? count_ : 2); }

 private:
  int face_[2] = {-1, -1};
  int count_ = 0;
};

using EdgeFaces = std::unordered_map<EdgeKey, EdgeUse>;

/// Triangles on each undirected edge.
EdgeFaces edge_faces(const SheetWork& w);

/// Per vertex: true when the vertex is on an edge used by exactly one triangle.
std::vector<char> boundary_vertices(const SheetWork& w);

/// Sum of the triangle corner angles at each vertex (radians).
std::vector<double> angle_sums(const SheetWork& w);

/// True when a triangle is degenerate for the solver: repeated vertex, or height below
/// kDroppedSliver of its longest edge (zero-area caps and needles, coincident corners).
bool is_degenerate(const SheetWork& w, const std::array<int, 3>& t);

/// Drops degenerate triangles and repeated copies of a triangle; returns how many went.
int drop_degenerate(SheetWork& w);

/// Gives every fan of triangles around a vertex its own copy of the vertex. Fans are separated
/// by boundary edges, edges with more than two triangles or inconsistently oriented triangles,
/// and the edges in `cut`. Afterwards every vertex has one fan (the mesh is manifold).
/// Returns how many vertices were added.
int split_vertices(SheetWork& w, const EdgeSet& cut);

/// Closes cracks narrower than `tolerance` (mm): boundary vertices closer than that are
/// merged, and a boundary vertex lying that close to another boundary edge is stitched into
/// it. Merging never shortens an edge below half its length. Returns how many vertices were
/// merged or stitched.
int stitch_gaps(SheetWork& w, double tolerance);

}  // namespace blankflat::sheet_detail
