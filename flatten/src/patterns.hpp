#pragma once
// The sparsity of the flattening's systems, which all follow the edges of the sheet, with the
// scatter of each triangle's element matrix into them: Pattern (the paper's 2n x 2n stiffness)
// and VertexPattern (the n x n systems, one unknown per vertex). Inline: the scatters are the
// inner loops of the assembly.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <complex>
#include <vector>

#include "element_mesh.hpp"
#include "numerics/sparse_pattern.hpp"

namespace blankflat::flatten_detail {

using Block6 = Eigen::Matrix<double, 6, 6>;

/// The real 2n x 2n stiffness of the paper's Newton-Raphson step; the dofs of vertex v are
/// 2v (x) and 2v + 1 (y). Lower triangle, column-major.
struct Pattern {
  SpMat matrix;
  const Edges& edges;

  explicit Pattern(const ElementMesh& s) : edges(s.edges) {
    const int n = s.n();
    const auto& start = edges.start;
    matrix.resize(2 * n, 2 * n);
    matrix.resizeNonZeros(6 * n + 4 * start[n] - 3 * n);
    int* outer = matrix.outerIndexPtr();
    int* inner = matrix.innerIndexPtr();
    int p = 0;
    for (int v = 0; v < n; ++v) {
      for (int col = 0; col < 2; ++col) {
        outer[2 * v + col] = p;
        if (col == 0) inner[p++] = 2 * v;
        inner[p++] = 2 * v + 1;
        for (int q = start[v]; q < start[v + 1]; ++q) {
          inner[p++] = 2 * edges.larger[q];
          inner[p++] = 2 * edges.larger[q] + 1;
        }
      }
    }
    outer[2 * n] = p;
    clear();
  }

  void clear() { std::fill(matrix.valuePtr(), matrix.valuePtr() + matrix.nonZeros(), 0.0); }

  /// Adds the symmetric 2x2 block `b` to the diagonal block of vertex v.
  void add_diagonal(int v, const Eigen::Matrix2d& b) {
    double* val = matrix.valuePtr();
    const int* outer = matrix.outerIndexPtr();
    val[outer[2 * v]] += b(0, 0);
    val[outer[2 * v] + 1] += b(1, 0);
    val[outer[2 * v + 1]] += b(1, 1);
  }

  /// Scatters a triangle's 6x6 element matrix (dofs x0 y0 x1 y1 x2 y2 of its corners).
  void add_element(int t, const std::array<int, 3>& f, const Block6& k) {
    double* val = matrix.valuePtr();
    const auto& of = edges.of[t];
    const int* outer = matrix.outerIndexPtr();
    for (int i = 0; i < 3; ++i) add_diagonal(f[i], k.block<2, 2>(2 * i, 2 * i));
    for (int e = 0; e < 3; ++e) {
      const int i = e, j = (e + 1) % 3;
      // Block with rows of the larger vertex and columns of the smaller one.
      const bool swap = f[i] < f[j];
      const int big = swap ? j : i, small = swap ? i : j;
      const int u = f[small];
      const Eigen::Matrix2d b = k.block<2, 2>(2 * big, 2 * small);
      const int base0 = outer[2 * u] + 2 + 2 * edges.rank(of[e], u);
      const int base1 = outer[2 * u + 1] + 1 + 2 * edges.rank(of[e], u);
      val[base0] += b(0, 0);
      val[base0 + 1] += b(1, 0);
      val[base1] += b(0, 1);
      val[base1 + 1] += b(1, 1);
    }
  }

  double mean_diagonal() const {
    const int* outer = matrix.outerIndexPtr();
    const double* val = matrix.valuePtr();
    double sum = 0.0;
    for (int c = 0; c < matrix.cols(); ++c) sum += val[outer[c]];
    return sum / static_cast<double>(matrix.cols());
  }
};

/// The real 2n x 2n unsymmetric matrix of the one-step solve's Jacobian, whole: the entries of
/// every vertex with itself and with each neighbour along an edge, column-major, each column's
/// rows ascending. The dofs of vertex v are 2v (x) and 2v + 1 (y). Values are summed in place,
/// so a new matrix of the pattern needs no sort (Eigen's setFromTriplets took half the time of
/// building the one-step Jacobian).
struct FullPattern {
  SpMat matrix;
  /// Per triangle, per corner pair 3 i + j: the value index of entry (2 F[i], 2 F[j]); entry
  /// (2 F[i] + r, 2 F[j] + c) is r + c * column[F[j]] further on.
  std::vector<std::array<int, 9>> slot;
  std::vector<int> column;  // per vertex: the entries in each of its two columns

  explicit FullPattern(const ElementMesh& s) {
    const int n = s.n();
    const Edges& edges = s.edges;
    std::vector<std::vector<int>> near(n);  // each vertex's neighbours and itself, ascending
    for (int v = 0; v < n; ++v) near[v].push_back(v);
    for (int v = 0; v < n; ++v)
      for (int q = edges.start[v]; q < edges.start[v + 1]; ++q) {
        near[v].push_back(edges.larger[q]);
        near[edges.larger[q]].push_back(v);
      }
    column.resize(n);
    int entries = 0;
    for (int v = 0; v < n; ++v) {
      std::sort(near[v].begin(), near[v].end());
      column[v] = 2 * static_cast<int>(near[v].size());
      entries += 2 * column[v];
    }
    matrix.resize(2 * n, 2 * n);
    matrix.resizeNonZeros(entries);
    int* outer = matrix.outerIndexPtr();
    int* inner = matrix.innerIndexPtr();
    int p = 0;
    for (int v = 0; v < n; ++v)
      for (int c = 0; c < 2; ++c) {
        outer[2 * v + c] = p;
        for (int u : near[v]) {
          inner[p++] = 2 * u;
          inner[p++] = 2 * u + 1;
        }
      }
    outer[2 * n] = p;
    slot.resize(s.m());
    for (int t = 0; t < s.m(); ++t)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          const std::vector<int>& rows = near[s.F[t][j]];
          const auto at = std::lower_bound(rows.begin(), rows.end(), s.F[t][i]) - rows.begin();
          slot[t][3 * i + j] = outer[2 * s.F[t][j]] + 2 * static_cast<int>(at);
        }
    clear();
  }

  void clear() { std::fill(matrix.valuePtr(), matrix.valuePtr() + matrix.nonZeros(), 0.0); }

  /// Adds a triangle's 6x6 element matrix (rows and columns x0 y0 x1 y1 x2 y2 of its corners).
  void add_element(int t, const std::array<int, 3>& f, const Block6& k) {
    double* val = matrix.valuePtr();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const int at = slot[t][3 * i + j], next = column[f[j]];
        val[at] += k(2 * i, 2 * j);
        val[at + 1] += k(2 * i + 1, 2 * j);
        val[at + next] += k(2 * i, 2 * j + 1);
        val[at + next + 1] += k(2 * i + 1, 2 * j + 1);
      }
  }

  /// Replaces the row and column of `dof` by those of the identity.
  void hold(int dof) {
    double* val = matrix.valuePtr();
    const int* outer = matrix.outerIndexPtr();
    const int* inner = matrix.innerIndexPtr();
    for (int q = outer[dof]; q < outer[dof + 1]; ++q) val[q] = 0.0;
    // The pattern is symmetric: the row is in the columns of the rows of its own column.
    for (int q = outer[dof]; q < outer[dof + 1]; ++q) {
      const int col = inner[q];
      const int* at = std::lower_bound(inner + outer[col], inner + outer[col + 1], dof);
      val[at - inner] = 0.0;
    }
    val[std::lower_bound(inner + outer[dof], inner + outer[dof + 1], dof) - inner] = 1.0;
  }
};

/// Sparsity of the n x n systems, one unknown per vertex. The intrinsic equations (eq. 1) are
/// complex-linear in the flat position x + i y, so their system is complex Hermitian, a quarter
/// of the size of the real 2n x 2n one; the release's metric is real and the same for x and y.
/// Lower triangle, column-major.
template <class Scalar>
struct VertexPattern {
  Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int> matrix;
  // per triangle: value index of corner pairs (0,1),(1,2),(2,0)
  std::vector<std::array<int, 3>> slot;

  explicit VertexPattern(const ElementMesh& s)
      : matrix(numerics::lower_pattern<Scalar>(s.edges.graph())) {
    const Edges& e = s.edges;
    const int* outer = matrix.outerIndexPtr();
    slot.resize(s.m());
    for (int t = 0; t < s.m(); ++t)
      for (int k = 0; k < 3; ++k) {
        const int u = std::min(s.F[t][k], s.F[t][(k + 1) % 3]);
        slot[t][k] = outer[u] + 1 + e.rank(e.of[t][k], u);
      }
    clear();
  }

  void clear() { std::fill(matrix.valuePtr(), matrix.valuePtr() + matrix.nonZeros(), Scalar(0.0)); }
  void add_diagonal(int v, double d) { matrix.valuePtr()[matrix.outerIndexPtr()[v]] += d; }

  /// Adds the Hermitian form sum_ij conj(z_i) M_ij z_j of one triangle's corners.
  void add_element(int t, const std::array<int, 3>& f, const Eigen::Matrix<Scalar, 3, 3>& M) {
    Scalar* val = matrix.valuePtr();
    const int* outer = matrix.outerIndexPtr();
    for (int i = 0; i < 3; ++i) val[outer[f[i]]] += std::real(M(i, i));
    for (int e = 0; e < 3; ++e) {
      const int i = e, j = (e + 1) % 3;
      // The stored entry is (row = larger vertex, column = smaller vertex).
      val[slot[t][e]] += f[i] > f[j] ? M(i, j) : M(j, i);
    }
  }

  double mean_diagonal() const {
    double sum = 0.0;
    for (int c = 0; c < matrix.cols(); ++c)
      sum += std::real(matrix.valuePtr()[matrix.outerIndexPtr()[c]]);
    return sum / static_cast<double>(matrix.cols());
  }
};

}  // namespace blankflat::flatten_detail
