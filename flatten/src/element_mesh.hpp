#pragma once
// The sheet as the solver sees it (ElementMesh, with its Edges), built and checked by prepare();
// and the types every stage of the flattening shares.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <complex>
#include <vector>

#include "core/trimesh.hpp"
#include "flatten/flatten.hpp"
#include "numerics/sparse_pattern.hpp"
#include "triangle_geometry.hpp"

namespace blankflat::flatten_detail {

using SpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Complex = std::complex<double>;
using Layout = Eigen::Matrix<double, Eigen::Dynamic, 2>;

/// Edges numbered by (smaller end, larger end): the edges from each vertex to its larger
/// neighbours are consecutive and ascending, which is the column structure of every
/// lower-triangular system of the flattening.
struct Edges {
  std::vector<int> start;              // edges whose smaller end is v: start[v] .. start[v + 1]
  std::vector<int> larger;             // per edge: its larger end
  std::vector<int> uses;               // per edge: how many triangle sides lie on it
  std::vector<std::array<int, 3>> of;  // per triangle: edges of its sides (0,1), (1,2), (2,0)
  int count() const { return static_cast<int>(larger.size()); }
  /// Position of edge e among the larger neighbours of its smaller end u.
  int rank(int e, int u) const { return e - start[u]; }
  /// The vertex graph, for the numerics.
  numerics::UpperGraph graph() const { return {start, larger}; }
};

/// The sheet as the solver sees it (not sheet/'s Sheet): only vertices that some triangle
/// uses, numbered in a fill-reducing order, with its edges and element geometry.
struct ElementMesh {
  Eigen::Matrix<double, Eigen::Dynamic, 3> V;
  std::vector<std::array<int, 3>> F;
  std::vector<double>
      weight;  // the face chart's stiffness (1 without), filler_stiffness for filler
  std::vector<char> real;
  std::vector<int> original;  // sheet vertex -> mesh vertex
  std::vector<LocalTriangle> ref;
  Edges edges;
  double mean_edge = 0.0;
  int n() const { return static_cast<int>(V.rows()); }
  int m() const { return static_cast<int>(F.size()); }
};

/// Throws Error (bad_option) when an option is out of range.
void check_options(const FlattenOptions& o);

/// The sheet of `mesh`, its vertices renumbered by numerics::elimination_order. Throws Error
/// when the mesh is empty, corrupt, not finite, in more than one piece, closed, all filler or
/// has a degenerate triangle.
ElementMesh prepare(const TriMesh& mesh, const FlattenOptions& o);

}  // namespace blankflat::flatten_detail
