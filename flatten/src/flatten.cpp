#include "flatten/flatten.hpp"

#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <algorithm>
#include <array>
#include <cfenv>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <future>
#include <memory>
#include <numbers>
#include <string>

#include "element.hpp"
#include "mesh/error.hpp"
#include "mesh/topology.hpp"
#include "numerics/ordering.hpp"
#include "numerics/sparse_pattern.hpp"
#include "numerics/spd_solver.hpp"

namespace blankflat {
namespace {

using numerics::Solves;
using numerics::SpdSolver;

using SpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Complex = std::complex<double>;
using Layout = Eigen::Matrix<double, Eigen::Dynamic, 2>;
using Block6 = Eigen::Matrix<double, 6, 6>;

// ---------------------------------------------------------------------------------------------
// The sheet as the solver sees it: only vertices that some triangle uses, numbered in a
// fill-reducing order, with its edges and element geometry.

/// Edges numbered by (smaller end, larger end): the edges from each vertex to its larger
/// neighbours are consecutive and ascending, which is the column structure of every
/// lower-triangular system below.
struct Edges {
  std::vector<int> start;              // edges whose smaller end is v: start[v] .. start[v + 1]
  std::vector<int> larger;             // per edge: its larger end
  std::vector<int> uses;               // per edge: how many triangle sides lie on it
  std::vector<std::array<int, 3>> of;  // per triangle: edges of its sides (0,1), (1,2), (2,0)
  int count() const { return static_cast<int>(larger.size()); }
  /// Position of edge e among the larger neighbours of its smaller end u.
  int rank(int e, int u) const { return e - start[u]; }
  numerics::UpperGraph graph() const { return {start, larger}; }
};

/// Counting sort of the triangle sides by smaller end, then a sort of each (short) bucket by
/// larger end: linear in the mesh size, where sorting all sides at once is not.
Edges edges_of(int n, const std::vector<std::array<int, 3>>& F) {
  const int m = static_cast<int>(F.size());
  std::vector<int> bucket(n + 1, 0);
  for (const auto& f : F)
    for (int k = 0; k < 3; ++k) ++bucket[std::min(f[k], f[(k + 1) % 3]) + 1];
  for (int v = 0; v < n; ++v) bucket[v + 1] += bucket[v];
  std::vector<std::pair<int, int>> sides(3 * static_cast<std::size_t>(m));  // (larger end, side)
  std::vector<int> fill(bucket.begin(), bucket.end() - 1);
  for (int t = 0; t < m; ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = F[t][k], b = F[t][(k + 1) % 3];
      sides[fill[std::min(a, b)]++] = {std::max(a, b), 3 * t + k};
    }
  Edges e;
  e.start.assign(n + 1, 0);
  e.of.resize(m);
  e.larger.reserve(3 * static_cast<std::size_t>(m) / 2 + n);
  e.uses.reserve(e.larger.capacity());
  for (int v = 0; v < n; ++v) {
    const auto first = sides.begin() + bucket[v], last = sides.begin() + bucket[v + 1];
    std::sort(first, last);
    for (auto it = first; it != last; ++it) {
      if (it == first || it->first != (it - 1)->first) {
        e.larger.push_back(it->first);
        e.uses.push_back(0);
      }
      ++e.uses.back();
      e.of[it->second / 3][it->second % 3] = e.count() - 1;
    }
    e.start[v + 1] = e.count();
  }
  return e;
}

/// Number of pieces connected across edges (triangles touching at a vertex only are apart).
int piece_count(int m, const Edges& e) {
  std::vector<int> parent(m), first(e.count(), -1);
  for (int t = 0; t < m; ++t) parent[t] = t;
  auto find = [&](int t) {
    while (parent[t] != t) t = parent[t] = parent[parent[t]];
    return t;
  };
  int pieces = m;
  for (int t = 0; t < m; ++t)
    for (int k = 0; k < 3; ++k) {
      int& other = first[e.of[t][k]];
      if (other < 0) {
        other = t;
        continue;
      }
      const int a = find(t), b = find(other);
      if (a != b) parent[std::max(a, b)] = std::min(a, b), --pieces;
    }
  return pieces;
}

struct Sheet {
  Eigen::Matrix<double, Eigen::Dynamic, 3> V;
  std::vector<std::array<int, 3>> F;
  std::vector<double> weight;  // 1 for real triangles, filler_stiffness for filler ones
  std::vector<char> real;
  std::vector<int> original;  // sheet vertex -> mesh vertex
  std::vector<detail::LocalTriangle> ref;
  Edges edges;
  double mean_edge = 0.0;
  int n() const { return static_cast<int>(V.rows()); }
  int m() const { return static_cast<int>(F.size()); }
};

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

void check_options(const FlattenOptions& o) {
  auto fail = [](const std::string& what) {
    throw Error("flatten: " + what, ErrorCode::bad_option);
  };
  if (!(o.youngs_modulus > 0) || !std::isfinite(o.youngs_modulus))
    fail("Young's modulus must be positive (got " + number(o.youngs_modulus) + " N/mm^2)");
  if (!(o.poisson >= 0 && o.poisson < 0.5))
    fail("Poisson ratio must be in [0, 0.5) (got " + number(o.poisson) + ")");
  if (!(o.thickness > 0) || !std::isfinite(o.thickness))
    fail("thickness must be positive (got " + number(o.thickness) + " mm)");
  if (!(o.filler_stiffness > 0) || !std::isfinite(o.filler_stiffness))
    fail("filler stiffness must be positive (got " + number(o.filler_stiffness) + ")");
  if (o.relaxation >= 0 && !(o.relaxation > 0 && o.relaxation <= 1))
    fail("relaxation must be in (0, 1] (got " + number(o.relaxation) + ")");
  if (std::isnan(o.displacement_tolerance) || std::isnan(o.force_tolerance))
    fail("tolerances must be numbers");
  if (o.max_iterations < 0) fail("the iteration cap must not be negative");
}

Sheet prepare(const TriMesh& mesh, const FlattenOptions& o) {
  const int nv = mesh.vertex_count(), nf = mesh.triangle_count();
  if (nv == 0 || nf == 0)
    throw Error("flatten: the mesh is empty; give a sheet with at least one triangle",
                ErrorCode::bad_mesh);
  if (!all_finite(mesh.V))
    throw Error(
        "flatten: the mesh has non-finite vertex coordinates (NaN or infinity); repair or "
        "re-export it",
        ErrorCode::bad_mesh);
  // Squared lengths of edges must stay finite: 1e9 mm (1000 km) is far beyond any sheet.
  constexpr double kMaxCoordinate = 1e9;
  if (mesh.V.cwiseAbs().maxCoeff() > kMaxCoordinate)
    throw Error(
        "flatten: vertex coordinates reach beyond 1e9 mm; the part's units or geometry are broken, "
        "re-export it in millimetres",
        ErrorCode::bad_mesh);
  if (mesh.face_tags.size() != 0 && mesh.face_tags.size() != nf)
    throw std::invalid_argument("flatten: face_tags must be empty or have one entry per triangle");
  if (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= nv)
    throw Error("flatten: a triangle refers to a vertex that does not exist; the mesh is corrupt",
                ErrorCode::bad_mesh);

  Sheet s;
  std::vector<int> index(nv, -1);
  for (int t = 0; t < nf; ++t)
    for (int k = 0; k < 3; ++k)
      if (index[mesh.F(t, k)] < 0) {
        index[mesh.F(t, k)] = static_cast<int>(s.original.size());
        s.original.push_back(mesh.F(t, k));
      }
  s.V.resize(static_cast<int>(s.original.size()), 3);
  for (int i = 0; i < s.n(); ++i) s.V.row(i) = mesh.V.row(s.original[i]);

  s.F.resize(nf);
  s.weight.resize(nf);
  s.real.resize(nf);
  s.ref = detail::rest_triangles(mesh);
  double edge_sum = 0.0;
  for (int t = 0; t < nf; ++t) {
    for (int k = 0; k < 3; ++k) s.F[t][k] = index[mesh.F(t, k)];
    const bool filler = mesh.face_tags.size() == nf && mesh.face_tags(t) == kFillerTag;
    s.real[t] = !filler;
    s.weight[t] = filler ? o.filler_stiffness : 1.0;
    const detail::LocalTriangle& r = s.ref[t];
    if (r.too_thin())
      throw Error("flatten: triangle " + std::to_string(t) +
                      " is degenerate (zero area, a repeated vertex or a needle); remove "
                      "degenerate triangles first",
                  ErrorCode::bad_mesh);
    edge_sum += r.a + std::hypot(r.b, r.c) + std::hypot(r.a - r.b, r.c);
  }
  s.mean_edge = edge_sum / (3.0 * nf);
  // The blank's area and every figure are measured over real triangles: filler alone has none.
  if (std::find(s.real.begin(), s.real.end(), 1) == s.real.end())
    throw Error(
        "flatten: every triangle is hole filler, so the sheet has no material to flatten; "
        "give the part's own triangles",
        ErrorCode::bad_mesh);

  const Edges edges = edges_of(s.n(), s.F);
  if (const int pieces = piece_count(nf, edges); pieces > 1)
    throw Error("flatten: the mesh has " + std::to_string(pieces) +
                    " separate pieces; flatten each piece on its own",
                ErrorCode::bad_mesh);
  if (std::find(edges.uses.begin(), edges.uses.end(), 1) == edges.uses.end())
    throw Error(
        "flatten: the mesh is a closed surface with no boundary; cut a seam before flattening",
        ErrorCode::closed_surface);

  // Every system of the solver has the vertex graph, so one ordering serves them all, and
  // numbering the vertices by it also keeps each element's vertices close in memory.
  const std::vector<int> order = numerics::elimination_order(edges.graph());
  std::vector<int> position(s.n());
  for (int k = 0; k < s.n(); ++k) position[order[k]] = k;
  const Eigen::Matrix<double, Eigen::Dynamic, 3> V = s.V;
  const std::vector<int> original = s.original;
  for (int k = 0; k < s.n(); ++k) {
    s.V.row(k) = V.row(order[k]);
    s.original[k] = original[order[k]];
  }
  for (auto& f : s.F)
    for (int& v : f) v = position[v];
  s.edges = edges_of(s.n(), s.F);
  return s;
}

// ---------------------------------------------------------------------------------------------
// Sparsity of the systems: all follow the edges of the sheet.

/// The real 2n x 2n stiffness of the paper's Newton-Raphson step; the dofs of vertex v are
/// 2v (x) and 2v + 1 (y). Lower triangle, column-major.
struct Pattern {
  SpMat matrix;
  const Edges& edges;

  explicit Pattern(const Sheet& s) : edges(s.edges) {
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

/// Sparsity of the n x n systems, one unknown per vertex. The intrinsic equations (eq. 1) are
/// complex-linear in the flat position x + i y, so their system is complex Hermitian, a quarter
/// of the size of the real 2n x 2n one; the release's metric is real and the same for x and y.
/// Lower triangle, column-major.
template <class Scalar>
struct VertexPattern {
  Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int> matrix;
  // per triangle: value index of corner pairs (0,1),(1,2),(2,0)
  std::vector<std::array<int, 3>> slot;

  explicit VertexPattern(const Sheet& s)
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

/// Interleaved degrees of freedom (x0 y0 x1 y1 ...) of the paper's 2n x 2n system, to and
/// from a layout.
Layout from_dofs(const Eigen::VectorXd& x) {
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>>(
      x.data(), x.size() / 2, 2);
}
Eigen::VectorXd to_dofs(const Layout& X) {
  Eigen::VectorXd x(2 * X.rows());
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>>(x.data(), X.rows(), 2) = X;
  return x;
}

double dot(const Layout& a, const Layout& b) { return (a.array() * b.array()).sum(); }

// ---------------------------------------------------------------------------------------------
// Initial planar graph (paper eq. 1-8).

/// The well-separated pair: the vertex farthest from the centroid, and the one farthest from
/// it. Both depend on the 3D shape only, so a moved or rotated input picks the same pair.
std::pair<int, int> far_pair(const Sheet& s) {
  const Eigen::RowVector3d centre = s.V.colwise().mean();
  int a = 0, b = 0;
  (s.V.rowwise() - centre).rowwise().squaredNorm().maxCoeff(&a);
  (s.V.rowwise() - s.V.row(a)).rowwise().squaredNorm().maxCoeff(&b);
  return {a, b};
}

/// A patch of triangles around the vertex nearest the centroid, unfolded across its edges so
/// that every patch triangle keeps its 3D shape: each added triangle brings one new vertex.
std::vector<std::pair<int, Eigen::Vector2d>> unfold_region(const Sheet& s) {
  const Eigen::RowVector3d centre = s.V.colwise().mean();
  int seed = 0;
  (s.V.rowwise() - centre).rowwise().squaredNorm().minCoeff(&seed);
  int first = 0;
  while (first < s.m() && std::find(s.F[first].begin(), s.F[first].end(), seed) == s.F[first].end())
    ++first;

  const int target = std::clamp(s.n() / 100, 3, 100);
  std::vector<char> placed(s.n(), 0);
  std::vector<Eigen::Vector2d> pos(s.n());
  std::vector<std::pair<int, Eigen::Vector2d>> held;
  auto place = [&](int v, const Eigen::Vector2d& p) {
    placed[v] = 1;
    pos[v] = p;
    held.emplace_back(v, p);
  };
  const auto& r0 = s.ref[first];
  place(s.F[first][0], {0.0, 0.0});
  place(s.F[first][1], {r0.a, 0.0});
  place(s.F[first][2], {r0.b, r0.c});

  // Triangles by vertex, to grow the patch.
  std::vector<std::vector<int>> around(s.n());
  for (int t = 0; t < s.m(); ++t)
    for (int v : s.F[t]) around[v].push_back(t);
  std::vector<int> queue{first};
  std::vector<char> used(s.m(), 0);
  used[first] = 1;
  for (std::size_t q = 0; q < queue.size() && static_cast<int>(held.size()) < target; ++q)
    for (int v : s.F[queue[q]])
      for (int t : around[v]) {
        if (used[t] || static_cast<int>(held.size()) >= target) continue;
        int k = 0, unplaced = 0;
        for (int c = 0; c < 3; ++c)
          if (!placed[s.F[t][c]]) ++unplaced, k = c;
        if (unplaced != 1) continue;
        // Corner k is new; the other two are placed: map the local frame onto them.
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        const auto& r = s.ref[t];
        const Eigen::Vector2d loc[3] = {{0.0, 0.0}, {r.a, 0.0}, {r.b, r.c}};
        const Eigen::Vector2d du = loc[j] - loc[i], dp = pos[s.F[t][j]] - pos[s.F[t][i]];
        const double ang = std::atan2(dp.y(), dp.x()) - std::atan2(du.y(), du.x());
        const Eigen::Matrix2d rot = Eigen::Rotation2Dd(ang).toRotationMatrix();
        place(s.F[t][k], pos[s.F[t][i]] + rot * (loc[k] - loc[i]));
        used[t] = 1;
        queue.push_back(t);
      }
  return held;
}

/// The Hermitian normal-equation block of one triangle: for every corner p1 (next p2,
/// previous p3), p1p3 - lambda R(alpha) p1p2 = 0 with the rest shape's angle alpha and length
/// ratio lambda (eq. 1, 3; the paper's 3D triangle, or its chart's exact shape). In complex
/// positions that residual is z3 - z1 - w (z2 - z1) with w = lambda e^(i alpha).
Eigen::Matrix3cd intrinsic_block(const Sheet& s, int t) {
  Eigen::Matrix3cd k = Eigen::Matrix3cd::Zero();
  const detail::LocalTriangle& r = s.ref[t];
  const Eigen::Vector2d q[3] = {{0.0, 0.0}, {r.a, 0.0}, {r.b, r.c}};  // counter-clockwise
  for (int c = 0; c < 3; ++c) {
    const Eigen::Vector2d e2 = q[(c + 1) % 3] - q[c], e3 = q[(c + 2) % 3] - q[c];
    const double l2 = e2.squaredNorm();
    const Complex w(e2.dot(e3) / l2, detail::cross(e2, e3) / l2);
    Eigen::RowVector3cd row;
    row(c) = w - 1.0;
    row((c + 1) % 3) = -w;
    row((c + 2) % 3) = 1.0;
    k.noalias() += s.weight[t] * row.adjoint() * row;
  }
  return k;
}

double real_area_ratio(const Sheet& s, const Layout& X) {
  double a3 = 0.0, a2 = 0.0;
  for (int t = 0; t < s.m(); ++t) {
    if (!s.real[t]) continue;
    const auto& f = s.F[t];
    a3 += s.ref[t].area();
    a2 += 0.5 * detail::cross(X.row(f[1]) - X.row(f[0]), X.row(f[2]) - X.row(f[0]));
  }
  return a3 / a2;
}

/// Scales X about its centroid so that the real triangles have their 3D area.
void scale_to_area(const Sheet& s, Layout& X) {
  const double ratio = real_area_ratio(s, X);
  if (!(ratio > 0) || !std::isfinite(ratio)) return;  // a degenerate start; the FEM sorts it out
  const Eigen::RowVector2d c = X.colwise().mean();
  X = ((X.rowwise() - c) * std::sqrt(ratio)).rowwise() + c;
}

Layout initial_graph(const Sheet& s, VertexPattern<Complex>& pattern, SpdSolver<Complex>& solver,
                     InitialConstraint constraint) {
  pattern.clear();
  for (int t = 0; t < s.m(); ++t) pattern.add_element(t, s.F[t], intrinsic_block(s, t));

  std::vector<std::pair<int, Eigen::Vector2d>> held;
  if (constraint == InitialConstraint::two_nodes) {
    const auto [a, b] = far_pair(s);
    held = {{a, {0.0, 0.0}}, {b, {(s.V.row(a) - s.V.row(b)).norm(), 0.0}}};
  } else {
    held = unfold_region(s);
  }
  // Penalty theta of eq. 6: large against the intrinsic equations, so the held nodes stay put.
  const double theta = 1e6 * pattern.mean_diagonal();
  Eigen::VectorXcd rhs = Eigen::VectorXcd::Zero(s.n());
  for (const auto& [v, p] : held) {
    pattern.add_diagonal(v, theta);
    rhs(v) = theta * Complex(p.x(), p.y());
  }
  if (!solver.factorize(pattern.matrix))
    throw Error(
        "flatten: the initial planar graph could not be solved; the mesh may have near-degenerate "
        "triangles",
        ErrorCode::bad_mesh);
  const Eigen::VectorXcd z = solver.solve(rhs);
  Layout X(s.n(), 2);
  X.col(0) = z.real();
  X.col(1) = z.imag();
  if (!all_finite(X))
    throw Error("flatten: the initial planar graph is not finite; check the mesh for slivers",
                ErrorCode::bad_mesh);
  scale_to_area(s, X);
  return X;
}

/// A layout that is guaranteed free of flips for a disk: the longest boundary loop on a circle
/// of its 3D length, every other vertex the average of its neighbours (Tutte's embedding).
Layout convex_layout(const TriMesh& mesh, const Sheet& s) {
  std::vector<int> index(mesh.vertex_count(), -1);
  for (int i = 0; i < s.n(); ++i) index[s.original[i]] = i;
  const auto loops = boundary_loops(mesh);
  auto length = [&](const std::vector<int>& loop) {
    double l = 0.0;
    for (std::size_t i = 0; i < loop.size(); ++i)
      l += (mesh.V.row(loop[i]) - mesh.V.row(loop[(i + 1) % loop.size()])).norm();
    return l;
  };
  const auto outer =
      *std::max_element(loops.begin(), loops.end(),
                        [&](const auto& x, const auto& y) { return length(x) < length(y); });
  const double total = length(outer), radius = total / (2.0 * std::numbers::pi);
  Layout X = Layout::Zero(s.n(), 2);
  std::vector<int> unknown(s.n(), 0);
  double run = 0.0;
  for (std::size_t i = 0; i < outer.size(); ++i) {
    const int v = index[outer[i]];
    X.row(v) << radius * std::cos(2.0 * std::numbers::pi * run / total),
        radius * std::sin(2.0 * std::numbers::pi * run / total);
    unknown[v] = -1;
    run += (mesh.V.row(outer[i]) - mesh.V.row(outer[(i + 1) % outer.size()])).norm();
  }
  int nu = 0;
  for (auto& u : unknown) u = u < 0 ? -1 : nu++;
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nu, 2);
  for (const auto& f : s.F)
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3];
      // Each interior edge is met twice (once per side): unit weight per triangle side.
      for (auto [p, q] : {std::pair{a, b}, std::pair{b, a}}) {
        if (unknown[p] < 0) continue;
        entries.emplace_back(unknown[p], unknown[p], 1.0);
        if (unknown[q] < 0)
          rhs.row(unknown[p]) += X.row(q);
        else
          entries.emplace_back(unknown[p], unknown[q], -1.0);
      }
    }
  SpMat L(nu, nu);
  L.setFromTriplets(entries.begin(), entries.end());
  Eigen::SimplicialLDLT<SpMat> ldlt(L);
  const Eigen::MatrixXd inside = ldlt.solve(rhs);
  for (int v = 0; v < s.n(); ++v)
    if (unknown[v] >= 0) X.row(v) = inside.row(unknown[v]);
  scale_to_area(s, X);
  return X;
}

// ---------------------------------------------------------------------------------------------
// FEM release (paper eq. 9-18).

struct Material {
  double d11, d12, d33;  // plane-stress elasticity matrix D, times the thickness h
};

struct Elements {
  std::vector<Eigen::Matrix<double, 2, 3>> grad;  // shape-function gradients in the local frame
  std::vector<double> volume;                     // A * weight (times h via Material)
  std::vector<Eigen::Vector2d> rot;               // co-rotation (cos, sin) of the current step
  std::vector<Eigen::Vector4d> stress;            // h A R sigma of the current step (column-major)
  std::vector<double> energy;                     // per element, summed in a fixed order
  std::vector<int> first, corner;                 // vertex -> (triangle * 3 + corner) incidence
};

/// Internal forces at X (gradient of the co-rotated CST energy with the rotations frozen) and
/// the elastic energy. `edge_frames` takes each element's rotation from its first edge, as the
/// paper does; otherwise the best-fit rotation (polar decomposition of the deformation gradient).
/// Element stresses first, then a gather per vertex: no scattered writes, so either loop can
/// be split across threads without changing the result.
double internal_forces(const Sheet& s, Elements& el, const Material& mat, bool edge_frames,
                       const Layout& X, Layout& f) {
  const int m = s.m(), n = s.n();
  const double* x = X.data();
  const double* y = X.data() + n;
  for (int t = 0; t < m; ++t) {
    const auto& v = s.F[t];
    const double* g = el.grad[t].data();  // gx0 gy0 gx1 gy1 gx2 gy2
    const double F00 = x[v[0]] * g[0] + x[v[1]] * g[2] + x[v[2]] * g[4];
    const double F01 = x[v[0]] * g[1] + x[v[1]] * g[3] + x[v[2]] * g[5];
    const double F10 = y[v[0]] * g[0] + y[v[1]] * g[2] + y[v[2]] * g[4];
    const double F11 = y[v[0]] * g[1] + y[v[1]] * g[3] + y[v[2]] * g[5];
    double c = edge_frames ? F00 : F00 + F11, sn = edge_frames ? F10 : F10 - F01;
    const double len = std::sqrt(c * c + sn * sn);
    if (len > 0) {
      c /= len;
      sn /= len;
    } else {
      c = 1.0, sn = 0.0;
    }
    el.rot[t] = {c, sn};
    // S = R^T F, strain in the co-rotated frame (eq. 13, 14).
    const double exx = c * F00 + sn * F10 - 1.0, eyy = -sn * F01 + c * F11 - 1.0;
    const double gxy = c * F01 + sn * F11 - sn * F00 + c * F10;
    const double w = el.volume[t];
    const double sxx = mat.d11 * exx + mat.d12 * eyy, syy = mat.d12 * exx + mat.d11 * eyy,
                 txy = mat.d33 * gxy;
    el.energy[t] = 0.5 * w * (sxx * exx + syy * eyy + txy * gxy);
    // f_i = h A R sigma grad N_i (eq. 15).
    el.stress[t] = {w * (c * sxx - sn * txy), w * (sn * sxx + c * txy), w * (c * txy - sn * syy),
                    w * (sn * txy + c * syy)};
  }
  f.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    double fx = 0.0, fy = 0.0;
    for (int k = el.first[i]; k < el.first[i + 1]; ++k) {
      const int t = el.corner[k] / 3, c = el.corner[k] % 3;
      const Eigen::Vector4d& P = el.stress[t];
      const double gx = el.grad[t](0, c), gy = el.grad[t](1, c);
      fx += P[0] * gx + P[2] * gy;
      fy += P[1] * gx + P[3] * gy;
    }
    f(i, 0) = fx;
    f(i, 1) = fy;
  }
  double energy = 0.0;
  for (double e : el.energy) energy += e;
  return energy;
}

/// Global stiffness of eq. 16: element stiffness B^T D B h A (eq. 10) in each element's
/// co-rotated frame. For an isotropic material that is the stiffness built from the rotated
/// gradients, so no explicit T^T k T product is needed.
void assemble_stiffness(const Sheet& s, const Elements& el, const Material& mat, Pattern& pattern) {
  pattern.clear();
  Block6 k;
  for (int t = 0; t < s.m(); ++t) {
    const Eigen::Vector2d r = el.rot[t];
    Eigen::Matrix2d R;
    R << r.x(), -r.y(), r.y(), r.x();
    const Eigen::Matrix<double, 2, 3> g = R * el.grad[t];
    const double w = el.volume[t];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const double xx = g(0, i) * g(0, j), yy = g(1, i) * g(1, j), xy = g(0, i) * g(1, j),
                     yx = g(1, i) * g(0, j);
        k(2 * i, 2 * j) = w * (mat.d11 * xx + mat.d33 * yy);
        k(2 * i, 2 * j + 1) = w * (mat.d12 * xy + mat.d33 * yx);
        k(2 * i + 1, 2 * j) = w * (mat.d12 * yx + mat.d33 * xy);
        k(2 * i + 1, 2 * j + 1) = w * (mat.d11 * yy + mat.d33 * xx);
      }
    pattern.add_element(t, s.F[t], k);
  }
}

/// Largest step in (0, limit] along D that keeps every counter-clockwise triangle
/// counter-clockwise, with a margin: the first root of its signed area, a quadratic in the step.
double safe_step(const Sheet& s, const Layout& X, const Layout& D, double limit) {
  double step = limit;
  for (int t = 0; t < s.m(); ++t) {
    const auto& f = s.F[t];
    const Eigen::Vector2d e1 = X.row(f[1]) - X.row(f[0]), e2 = X.row(f[2]) - X.row(f[0]);
    const Eigen::Vector2d d1 = D.row(f[1]) - D.row(f[0]), d2 = D.row(f[2]) - D.row(f[0]);
    const double c0 = detail::cross(e1, e2);
    if (c0 <= 0) continue;  // already flipped: it is free to come back
    const double c1 = detail::cross(e1, d2) + detail::cross(d1, e2), c2 = detail::cross(d1, d2);
    // Smallest positive root of c0 + c1 x + c2 x^2.
    double root = INFINITY;
    if (std::abs(c2) < 1e-300) {
      if (c1 < 0) root = -c0 / c1;
    } else {
      const double disc = c1 * c1 - 4.0 * c2 * c0;
      if (disc >= 0) {
        const double sq = std::sqrt(disc);
        const double q = -0.5 * (c1 + (c1 >= 0 ? sq : -sq));
        for (double r : {q / c2, c0 / q})
          if (r > 0) root = std::min(root, r);
      }
    }
    step = std::min(step, 0.8 * root);
  }
  return step;
}

int flipped(const Sheet& s, const Layout& X) {
  int count = 0;
  for (const auto& f : s.F)
    if (detail::cross(X.row(f[1]) - X.row(f[0]), X.row(f[2]) - X.row(f[0])) <= 0) ++count;
  return count;
}

struct Release {
  bool converged = false;
  int iterations = 0;
};

struct ReleaseSettings {
  double relaxation = 1.0;
  double displacement_tolerance = 0.0;
  double force_tolerance = 0.0;
  int max_iterations = 0;
  std::pair<int, int> anchors;
  const std::function<void(const IterationInfo&)>* progress = nullptr;
};

Elements make_elements(const Sheet& s) {
  Elements el;
  el.grad.resize(s.m());
  el.volume.resize(s.m());
  el.rot.resize(s.m());
  el.stress.resize(s.m());
  el.energy.resize(s.m());
  for (int t = 0; t < s.m(); ++t) {
    el.grad[t] = s.ref[t].gradients();
    el.volume[t] = s.ref[t].area() * s.weight[t];
  }
  el.first.assign(s.n() + 1, 0);
  for (const auto& f : s.F)
    for (int v : f) ++el.first[v + 1];
  for (int i = 0; i < s.n(); ++i) el.first[i + 1] += el.first[i];
  el.corner.resize(3 * s.m());
  std::vector<int> fill(el.first.begin(), el.first.end() - 1);
  for (int t = 0; t < s.m(); ++t)
    for (int c = 0; c < 3; ++c) el.corner[fill[s.F[t][c]]++] = 3 * t + c;
  return el;
}

/// Bookkeeping shared by both releases: the eq. 17/18 norms, history, progress, criteria.
class Monitor {
 public:
  Monitor(const Sheet& s, const ReleaseSettings& set, FlatResult& result)
      : n_(s.n()), set_(set), result_(result) {}
  double norm(const Layout& v) const { return v.norm() / n_; }
  bool balanced(const Layout& f) const { return norm(f) < set_.force_tolerance; }
  /// Records one step; true when either criterion is met.
  bool step(int it, const Layout& dq, double step, const Layout& f) {
    IterationInfo info;
    info.iteration = it;
    info.displacement_norm = norm(dq);
    info.force_norm = norm(f);
    info.step = step;
    result_.history.push_back(info);
    if (set_.progress && *set_.progress) (*set_.progress)(info);
    return info.force_norm < set_.force_tolerance ||
           info.displacement_norm < set_.displacement_tolerance;
  }

 private:
  double n_;
  const ReleaseSettings& set_;
  FlatResult& result_;
};

/// The paper's release (eq. 16): Newton-Raphson with the co-rotated stiffness of the current
/// edge-aligned frames, refactorized every step, relaxed by omega (shortened only where a full
/// step would flip a triangle).
Release newton_release(const Sheet& s, Elements& el, bool cholmod, const Material& mat,
                       const ReleaseSettings& set, Layout& X, FlatResult& result) {
  Pattern pattern(s);
  SpdSolver<double> solver(cholmod, Solves::one);
  Monitor monitor(s, set, result);
  Layout f;
  internal_forces(s, el, mat, true, X, f);
  Release out;
  if (monitor.balanced(f)) {
    out.converged = true;
    return out;
  }
  for (int it = 1; it <= set.max_iterations; ++it) {
    assemble_stiffness(s, el, mat, pattern);
    // Rigid-body modes: hold the anchor (both directions) and the far node across the line
    // between them. Any positive stiffness does: the internal forces have no net force.
    const double hold = pattern.mean_diagonal();
    const auto [a, b] = set.anchors;
    pattern.add_diagonal(a, hold * Eigen::Matrix2d::Identity());
    Eigen::Vector2d across = X.row(b) - X.row(a);
    across = Eigen::Vector2d(-across.y(), across.x()).normalized();
    pattern.add_diagonal(b, hold * across * across.transpose());
    if (!solver.factorize(pattern.matrix)) break;
    const Layout D = from_dofs(-solver.solve(to_dofs(f)));
    if (!all_finite(D)) break;
    const double step = safe_step(s, X, D, set.relaxation);
    X += step * D;
    internal_forces(s, el, mat, true, X, f);
    out.iterations = it;
    if (monitor.step(it, D, step, f)) {
      out.converged = true;
      break;
    }
  }
  return out;
}

/// The metric of blankflat's release: the stiffness of one displacement component averaged over
/// the in-plane directions, which neither the element rotations nor the coupling of x and y
/// touch. An element stiffens u_x by d11 along x and d33 along y (d11 = (2 mu + lambda) h and
/// d33 = mu h in plane stress); the average over rotations is (d11 + d33) / 2 in every
/// direction, so the metric is (d11 + d33) A |grad u|^2 / 4 per element, a real Laplacian shared
/// by x and y and held at the anchor against translation. Measured against d11 alone: 23 instead
/// of 32 iterations on the 30k-triangle fender, 19 instead of 25 on the 250k floor, at the same
/// tolerance. It depends on the 3D sheet only, so it is factorized once, and can be while the
/// initial graph is solved. Null when it is not positive definite.
std::unique_ptr<SpdSolver<double>> factorize_metric(const Sheet& s, const Elements& el,
                                                    const Material& mat, int anchor, bool cholmod) {
  VertexPattern<double> pattern(s);
  const double half_modulus = 0.25 * (mat.d11 + mat.d33);
  for (int t = 0; t < s.m(); ++t) {
    const auto& g = el.grad[t];
    const Eigen::Matrix3d M = el.volume[t] * half_modulus * (g.transpose() * g);
    pattern.add_element(t, s.F[t], M);
  }
  pattern.add_diagonal(anchor, pattern.mean_diagonal());
  auto solver = std::make_unique<SpdSolver<double>>(cholmod, Solves::many);
  if (!solver->factorize(pattern.matrix)) return nullptr;
  return solver;
}

/// blankflat's release: the same equilibrium (internal forces of co-rotated CST elements with
/// best-fit rotations, which are exactly the gradient of the co-rotated elastic energy), reached
/// by L-BFGS over the metric above (a sixteenth of the work of refactorizing the paper's
/// 2n x 2n stiffness every step). What the metric leaves out (the rotations, the direction
/// dependence of the stiffness and the coupling of x and y), L-BFGS learns. Steps are cut back
/// until the energy decreases (Armijo) and never flip a triangle.
Release lbfgs_release(const Sheet& s, Elements& el, const SpdSolver<double>& metric,
                      const Material& mat, const ReleaseSettings& set, Layout& X,
                      FlatResult& result) {
  Monitor monitor(s, set, result);
  // The real Hessian of x^T M x is 2 M: the preconditioned direction is (2 M)^-1 g. Every
  // buffer below keeps its storage from one iteration to the next.
  auto precondition = [&](const Layout& g, Layout& d) {
    if (!metric.solve_into(g, d)) return false;
    d *= 0.5;
    return true;
  };

  constexpr int memory = 8;
  std::vector<Layout> S, Y;  // oldest first
  std::vector<double> rho, alpha;
  Layout f, f_new, trial, q, d;
  double energy = internal_forces(s, el, mat, false, X, f);
  Release out;
  if (monitor.balanced(f)) {
    out.converged = true;
    return out;
  }
  for (int it = 1; it <= set.max_iterations; ++it) {
    // Two-loop recursion.
    q = f;
    alpha.resize(S.size());
    for (int k = static_cast<int>(S.size()) - 1; k >= 0; --k) {
      alpha[k] = rho[k] * dot(S[k], q);
      q -= alpha[k] * Y[k];
    }
    if (!precondition(q, d)) break;
    for (std::size_t k = 0; k < S.size(); ++k) d += (alpha[k] - rho[k] * dot(Y[k], d)) * S[k];
    d = -d;
    double slope = dot(f, d);
    if (!(slope < 0)) {  // memory gone stale: restart from the metric alone
      S.clear(), Y.clear(), rho.clear();
      if (!precondition(f, d)) break;
      d = -d;
      slope = dot(f, d);
    }
    double step = safe_step(s, X, d, set.relaxation);
    trial = X + step * d;
    double e_new = internal_forces(s, el, mat, false, trial, f_new);
    for (int cut = 0; cut < 30 && !(e_new <= energy + 1e-4 * step * slope); ++cut) {
      step *= 0.5;
      trial = X + step * d;
      e_new = internal_forces(s, el, mat, false, trial, f_new);
    }
    if (!(e_new <= energy)) break;  // no descent left: the energy is as low as it gets
    d *= step;                      // the step taken
    q = f_new - f;                  // the change of gradient
    const double sy = dot(d, q);
    if (sy > 1e-16 * d.norm() * q.norm()) {
      if (static_cast<int>(S.size()) < memory) {
        S.emplace_back(), Y.emplace_back(), rho.emplace_back();
      } else {  // the oldest pair's storage takes the newest
        std::rotate(S.begin(), S.begin() + 1, S.end());
        std::rotate(Y.begin(), Y.begin() + 1, Y.end());
        std::rotate(rho.begin(), rho.begin() + 1, rho.end());
      }
      S.back() = d;
      Y.back() = q;
      rho.back() = 1.0 / sy;
    }
    X.swap(trial);
    f.swap(f_new);
    energy = e_new;
    out.iterations = it;
    if (monitor.step(it, d, step, f)) {
      out.converged = true;
      break;
    }
  }
  out.converged = out.converged || monitor.balanced(f);
  return out;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

FlatResult flatten(const TriMesh& mesh, const FlattenOptions& options) {
  check_options(options);
  const auto t0 = std::chrono::steady_clock::now();
  Sheet s = prepare(mesh, options);
  const bool paper = options.method == FlattenMethod::paper;
  const double nu = options.poisson, h = options.thickness, E = options.youngs_modulus;
  const double d = E * h / (1.0 - nu * nu);
  const Material mat{d, nu * d, 0.5 * (1.0 - nu) * d};
  Elements el = make_elements(s);
  ReleaseSettings set;
  set.anchors = far_pair(s);

  // The metric does not depend on the initial graph: factorize both at once, except on small
  // sheets, where starting a thread costs about what it saves (measured: 10 % faster at 6 000
  // and 15 000 vertices). The second thread takes the caller's floating-point environment, so
  // traps the caller enabled hold there too.
  std::future<std::unique_ptr<SpdSolver<double>>> metric;
  if (!paper) {
    constexpr int kParallelVertices = 5000;
    const bool parallel = options.parallel && s.n() >= kParallelVertices;
    std::fenv_t caller;
    std::fegetenv(&caller);
    metric = std::async(parallel ? std::launch::async : std::launch::deferred, [&, caller] {
      std::fesetenv(&caller);
      return factorize_metric(s, el, mat, set.anchors.first, options.use_cholmod);
    });
  }
  Layout X;
  {
    VertexPattern<Complex> pattern(s);
    SpdSolver<Complex> solver(options.use_cholmod, Solves::one);
    X = initial_graph(s, pattern, solver, options.constraint);
  }
  FlatResult result;
  result.initial_seconds = seconds_since(t0);

  const auto t1 = std::chrono::steady_clock::now();
  // The paper's precisions (section III.2) are absolute: 1e-2 for the displacement and 1e-3
  // for the force criterion; it gives no value for omega (0 < omega < 1). The standard mode
  // asks for equilibrium relative to the sheet: RMS force below 1e-7 of E h times the mean edge
  // (the force a strain of 1e-7 makes; on a 1.2 m floor panel the blank is then within 0.1 um
  // of its exact equilibrium, and a sliver-edged part whose contour still crossed itself at
  // 1e-6 comes out clean), RMS step below 1e-9 of the mean edge.
  const double rms = 1.0 / std::sqrt(static_cast<double>(s.n()));  // eq. 17/18 norm = RMS / sqrt(n)
  set.relaxation = options.relaxation > 0 ? options.relaxation : paper ? 0.7 : 1.0;
  set.displacement_tolerance = options.displacement_tolerance >= 0 ? options.displacement_tolerance
                               : paper                             ? 1e-2
                                                                   : 1e-9 * s.mean_edge * rms;
  set.force_tolerance = options.force_tolerance >= 0 ? options.force_tolerance
                        : paper                      ? 1e-3
                                                     : 1e-7 * E * h * s.mean_edge * rms;
  set.max_iterations = options.max_iterations;
  set.progress = &options.progress;
  std::unique_ptr<SpdSolver<double>> metric_solver = paper ? nullptr : metric.get();

  auto release = [&](Layout& Y) -> Release {
    if (paper) return newton_release(s, el, options.use_cholmod, mat, set, Y, result);
    if (!metric_solver) return {};
    return lbfgs_release(s, el, *metric_solver, mat, set, Y, result);
  };
  // Orientation: the intrinsic equations lay counter-clockwise triangles out counter-clockwise,
  // so flips can only come from a strongly curved sheet. The release may undo them; if it does
  // not, it starts again from a layout that has none and keeps it so.
  Release r = release(X);
  if (flipped(s, X) > 0) {
    X = convex_layout(mesh, s);
    result.history.clear();
    r = release(X);
  }
  // Filler rests in the shape of a patch faired over the hole in 3D, which need not be the
  // shape the sheet around it develops to (a hole across a bend developed on its neutral
  // radius), so it pulls on the hole's edge a little. Released once, it takes the flat shape
  // it reached as its rest shape and the release runs again: it then holds the hole without
  // pulling, and the sheet settles at its own equilibrium.
  if (std::find(s.real.begin(), s.real.end(), 0) != s.real.end() && flipped(s, X) == 0) {
    for (int t = 0; t < s.m(); ++t) {
      if (s.real[t]) continue;
      const auto corner = [&](int k) {
        return Eigen::Vector3d(X(s.F[t][k], 0), X(s.F[t][k], 1), 0.0);
      };
      const detail::LocalTriangle flat = detail::local_triangle(corner(0), corner(1), corner(2));
      if (!flat.too_thin()) s.ref[t] = flat;
    }
    el = make_elements(s);
    if (!paper)
      metric_solver = factorize_metric(s, el, mat, set.anchors.first, options.use_cholmod);
    const int before = r.iterations;
    r = release(X);
    r.iterations += before;
  }
  result.converged = r.converged && flipped(s, X) == 0;
  result.iterations = r.iterations;
  result.fem_seconds = seconds_since(t1);

  result.uv = Layout::Zero(mesh.vertex_count(), 2);
  for (int i = 0; i < s.n(); ++i) result.uv.row(s.original[i]) = X.row(i);
  result.distortion = measure_distortion(mesh, result.uv);
  // Seen on sheets that only look like disks: a hole or notch touching the boundary at one
  // vertex, where Tutte's circle visits that vertex twice.
  if (result.distortion.flipped_triangles > 0)
    throw Error("flatten: every flat layout tried folds " +
                    std::to_string(result.distortion.flipped_triangles) +
                    " triangles over, so the sheet is not a plain disk (a hole or notch may touch "
                    "its edge at one "
                    "vertex); cut it into simpler pieces",
                ErrorCode::folded);
  return result;
}

}  // namespace blankflat
