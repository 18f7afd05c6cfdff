#pragma once
// The sparsity of a system with one unknown per vertex of an undirected graph, the form the
// solvers in spd_solver.hpp and the ordering in ordering.hpp take.

#include <Eigen/SparseCore>
#include <span>

namespace blankflat::numerics {

/// An undirected graph on vertices 0 .. n - 1 with every edge listed once, under its smaller
/// end: the larger neighbours of v are larger[start[v]] .. larger[start[v + 1] - 1], ascending.
/// `start` has n + 1 entries.
struct UpperGraph {
  std::span<const int> start;
  std::span<const int> larger;
  int vertex_count() const { return static_cast<int>(start.size()) - 1; }
  int edge_count() const { return static_cast<int>(larger.size()); }
};

/// The n x n lower-triangular pattern of the graph, column-major: per column v the diagonal
/// first, then v's larger neighbours in ascending order, so the entry of edge k sits at value
/// index outer[v] + 1 + (k - start[v]). Values are left unset.
template <class Scalar>
Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int> lower_pattern(const UpperGraph& g) {
  const int n = g.vertex_count();
  Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int> lower(n, n);
  lower.resizeNonZeros(n + g.edge_count());
  int* outer = lower.outerIndexPtr();
  int* inner = lower.innerIndexPtr();
  int q = 0;
  for (int v = 0; v < n; ++v) {
    outer[v] = q;
    inner[q++] = v;
    for (int k = g.start[v]; k < g.start[v + 1]; ++k) inner[q++] = g.larger[k];
  }
  outer[n] = q;
  return lower;
}

}  // namespace blankflat::numerics
