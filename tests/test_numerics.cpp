// numerics/: the SPD solver (SimplicialLDLT and CHOLMOD's two kinds of factor) on 1-D, 2-D and
// 3-D Laplacians whose right-hand sides are multiplied out here, entry by entry, from chosen
// exact solutions, real and complex (Hermitian), one column and two; its documented failures
// (false for a matrix that is not positive definite) and its floating-point trap policy; the
// fill-reducing elimination order (a permutation, no fill on a star, far less on a tree and a
// grid, the same solution); the lower-triangle pattern's layout; and the LU solver on small
// unsymmetric systems worked out by hand, singular ones and refactorizations.

#include <algorithm>
#include <catch2/catch.hpp>
#include <cfenv>
#include <cmath>
#include <complex>
#include <fstream>
#include <limits>
#include <numeric>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "numerics/lu_solver.hpp"
#include "numerics/ordering.hpp"
#include "numerics/sparse_pattern.hpp"
#include "numerics/spd_solver.hpp"

using namespace blankflat::numerics;
using Complex = std::complex<double>;

namespace {

double conj_of(double v) { return v; }
Complex conj_of(Complex v) { return std::conj(v); }

/// The coupling of two neighbours: -1, or for a complex system -e^(i angle) (a "magnetic"
/// Laplacian, Hermitian with the same diagonal dominance).
template <class Scalar>
Scalar bond(double angle);
template <>
double bond<double>(double) {
  return -1.0;
}
template <>
Complex bond<Complex>(double angle) {
  return -std::polar(1.0, angle);
}

template <class Scalar>
struct Entry {
  int row, col;
  Scalar value;
};

/// A square matrix as the full list of its entries (both triangles): the reference the tests
/// multiply by hand, independent of the solvers.
template <class Scalar>
struct System {
  int n = 0;
  std::vector<Entry<Scalar>> entries;
  void add(int r, int c, Scalar v) { entries.push_back({r, c, v}); }
  /// A(r, c) = v and A(c, r) = conj(v).
  void couple(int r, int c, Scalar v) {
    add(r, c, v);
    add(c, r, conj_of(v));
  }
};

/// The 1-D Dirichlet Laplacian (2 + shift on the diagonal) of a path of n vertices.
template <class Scalar>
System<Scalar> path_laplacian(int n, double shift = 0.0, double angle = 0.7) {
  System<Scalar> s;
  s.n = n;
  for (int i = 0; i < n; ++i) {
    s.add(i, i, Scalar(2.0 + shift));
    if (i + 1 < n) s.couple(i + 1, i, bond<Scalar>(angle * (i % 5)));
  }
  return s;
}

/// The 1-D Neumann Laplacian of a path: singular (its rows sum to zero), positive semidefinite.
System<double> neumann_path(int n) {
  System<double> s;
  s.n = n;
  for (int i = 0; i < n; ++i) {
    s.add(i, i, i == 0 || i == n - 1 ? 1.0 : 2.0);
    if (i + 1 < n) s.couple(i + 1, i, -1.0);
  }
  return s;
}

/// The 5-point Dirichlet Laplacian of an nx x ny grid, vertex x + nx y.
template <class Scalar>
System<Scalar> grid_laplacian(int nx, int ny, double shift = 0.0) {
  System<Scalar> s;
  s.n = nx * ny;
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const int v = x + nx * y;
      s.add(v, v, Scalar(4.0 + shift));
      if (x + 1 < nx) s.couple(v + 1, v, bond<Scalar>(0.3 * (y + 1)));
      if (y + 1 < ny) s.couple(v + nx, v, bond<Scalar>(0.0));
    }
  return s;
}

/// The 7-point Dirichlet Laplacian of an m x m x m grid.
template <class Scalar>
System<Scalar> cube_laplacian(int m, double shift = 0.0) {
  System<Scalar> s;
  s.n = m * m * m;
  for (int z = 0; z < m; ++z)
    for (int y = 0; y < m; ++y)
      for (int x = 0; x < m; ++x) {
        const int v = x + m * (y + m * z);
        s.add(v, v, Scalar(6.0 + shift));
        if (x + 1 < m) s.couple(v + 1, v, bond<Scalar>(0.2 * (y + 2 * z)));
        if (y + 1 < m) s.couple(v + m, v, bond<Scalar>(0.0));
        if (z + 1 < m) s.couple(v + m * m, v, bond<Scalar>(0.0));
      }
  return s;
}

template <class Scalar>
System<Scalar> negated(System<Scalar> s) {
  for (auto& e : s.entries) e.value = -e.value;
  return s;
}

/// The lower triangle, column-major and compressed: what SpdSolver takes.
template <class Scalar>
Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int> lower(const System<Scalar>& s) {
  std::vector<Eigen::Triplet<Scalar, int>> t;
  for (const auto& e : s.entries)
    if (e.row >= e.col) t.emplace_back(e.row, e.col, e.value);
  Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int> a(s.n, s.n);
  a.setFromTriplets(t.begin(), t.end());
  a.makeCompressed();
  return a;
}

/// A x, one entry at a time.
template <class Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> multiply_out(
    const System<Scalar>& s, const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& x) {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> b = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>::Zero(s.n);
  for (const auto& e : s.entries) b[e.row] += e.value * x[e.col];
  return b;
}

/// A chosen solution of size about one, different for each `seed`.
template <class Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> exact(int n, double seed);
template <>
Eigen::VectorXd exact<double>(int n, double seed) {
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = std::sin(0.37 * i + seed) + 0.5 * std::cos(0.011 * i * i);
  return x;
}
template <>
Eigen::VectorXcd exact<Complex>(int n, double seed) {
  Eigen::VectorXcd x(n);
  for (int i = 0; i < n; ++i)
    x[i] = Complex(std::sin(0.37 * i + seed), std::cos(0.23 * i - seed) + 0.25);
  return x;
}

/// max |x - want| / max |want|, or infinity when the sizes differ.
template <class V, class W>
double relative_error(const V& x, const W& want) {
  if (x.rows() != want.rows() || x.cols() != want.cols())
    return std::numeric_limits<double>::infinity();
  return (x - want).cwiseAbs().maxCoeff() / want.cwiseAbs().maxCoeff();
}

struct Backend {
  bool cholmod;
  Solves solves;
  const char* name;
};
const Backend kBackends[] = {{false, Solves::many, "SimplicialLDLT"},
                             {true, Solves::one, "CHOLMOD for one solve"},
                             {true, Solves::many, "CHOLMOD for many solves"}};

/// Factorizes s with each backend and solves s x = s x* for x*.
template <class Scalar>
void check_solves_exactly(const System<Scalar>& s) {
  const auto a = lower(s);
  const auto want = exact<Scalar>(s.n, 0.4);
  const auto b = multiply_out(s, want);
  for (const Backend& backend : kBackends) {
    INFO(backend.name);
    SpdSolver<Scalar> solver(backend.cholmod, backend.solves, false, 0);
    REQUIRE(solver.factorize(a));
    const auto x = solver.solve(b);
    CHECK(relative_error(x, want) < 1e-10);
  }
}

/// An undirected graph held as UpperGraph's arrays, built from an edge list.
struct Graph {
  int n = 0;
  std::vector<int> start, larger;
  Graph(int vertices, std::vector<std::pair<int, int>> edges) : n(vertices) {
    for (auto& [a, b] : edges)
      if (a > b) std::swap(a, b);
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    start.assign(n + 1, 0);
    for (const auto& [a, b] : edges) {
      ++start[a + 1];
      larger.push_back(b);
    }
    for (int v = 0; v < n; ++v) start[v + 1] += start[v];
  }
  UpperGraph view() const { return {start, larger}; }
};

Graph grid_graph(int nx, int ny) {
  std::vector<std::pair<int, int>> edges;
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const int v = x + nx * y;
      if (x + 1 < nx) edges.emplace_back(v, v + 1);
      if (y + 1 < ny) edges.emplace_back(v, v + nx);
    }
  return Graph(nx * ny, edges);
}

Graph star_graph(int n) {  // centre 0
  std::vector<std::pair<int, int>> edges;
  for (int v = 1; v < n; ++v) edges.emplace_back(0, v);
  return Graph(n, edges);
}

Graph binary_tree(int n) {  // root 0, children 2v + 1 and 2v + 2
  std::vector<std::pair<int, int>> edges;
  for (int v = 1; v < n; ++v) edges.emplace_back((v - 1) / 2, v);
  return Graph(n, edges);
}

bool is_permutation_of_vertices(const std::vector<int>& order, int n) {
  if (static_cast<int>(order.size()) != n) return false;
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < n; ++i)
    if (sorted[i] != i) return false;
  return true;
}

/// The fill of eliminating the graph's vertices in `order` (order[k] eliminated k-th): the
/// edges the elimination adds between the remaining neighbours of each vertex eliminated.
long fill_of(const Graph& g, const std::vector<int>& order) {
  std::vector<std::set<int>> adjacent(g.n);
  for (int v = 0; v < g.n; ++v)
    for (int k = g.start[v]; k < g.start[v + 1]; ++k) {
      adjacent[v].insert(g.larger[k]);
      adjacent[g.larger[k]].insert(v);
    }
  long fill = 0;
  for (const int v : order) {
    const std::vector<int> rest(adjacent[v].begin(), adjacent[v].end());
    for (const int u : rest) adjacent[u].erase(v);
    for (size_t i = 0; i < rest.size(); ++i)
      for (size_t j = i + 1; j < rest.size(); ++j)
        if (adjacent[rest[i]].insert(rest[j]).second) {
          adjacent[rest[j]].insert(rest[i]);
          ++fill;
        }
    adjacent[v].clear();
  }
  return fill;
}

/// s with vertex order[k] renumbered k.
template <class Scalar>
System<Scalar> renumbered(const System<Scalar>& s, const std::vector<int>& order) {
  std::vector<int> position(s.n);
  for (int k = 0; k < s.n; ++k) position[order[k]] = k;
  System<Scalar> p;
  p.n = s.n;
  for (const auto& e : s.entries) p.add(position[e.row], position[e.col], e.value);
  return p;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// SpdSolver

TEMPLATE_TEST_CASE("numerics: SpdSolver solves a 1-D Laplacian for a chosen exact solution",
                   "[numerics][spd]", double, Complex) {
  check_solves_exactly(path_laplacian<TestType>(60));
}

TEMPLATE_TEST_CASE("numerics: SpdSolver solves a 2-D 5-point Laplacian for a chosen exact solution",
                   "[numerics][spd]", double, Complex) {
  check_solves_exactly(grid_laplacian<TestType>(20, 15));
}

TEMPLATE_TEST_CASE("numerics: SpdSolver solves a 3-D 7-point Laplacian with a large factor",
                   "[numerics][spd]", double, Complex) {
  // 1728 unknowns in their natural order: a band of 144, about 150 flops per factor entry,
  // over the switch (100) where CHOLMOD for one solve takes the supernodal factor.
  check_solves_exactly(cube_laplacian<TestType>(12));
}

TEST_CASE("numerics: the complex SpdSolver uses the Hermitian matrix and not its transpose",
          "[numerics][spd]") {
  // With complex couplings A differs from its transpose: a solver taking the lower triangle
  // as symmetric instead of Hermitian solves another system, and misses x*.
  const auto s = grid_laplacian<Complex>(9, 7);
  const auto want = exact<Complex>(s.n, 1.1);
  const auto b = multiply_out(s, want);
  System<Complex> transposed = s;
  for (auto& e : transposed.entries) std::swap(e.row, e.col);
  REQUIRE(relative_error(multiply_out(transposed, want), b) > 0.1);
  for (const Backend& backend : kBackends) {
    INFO(backend.name);
    SpdSolver<Complex> solver(backend.cholmod, backend.solves, false, 0);
    REQUIRE(solver.factorize(lower(s)));
    CHECK(relative_error(solver.solve(b), want) < 1e-10);
  }
}

TEMPLATE_TEST_CASE("numerics: SpdSolver solve_into solves two right-hand sides at once",
                   "[numerics][spd]", double, Complex) {
  using Columns = typename SpdSolver<TestType>::Columns;
  const auto s = grid_laplacian<TestType>(17, 11);
  Columns want(s.n, 2), b(s.n, 2), want2(s.n, 2), b2(s.n, 2);
  want << exact<TestType>(s.n, 0.0), exact<TestType>(s.n, 2.5);
  want2 << exact<TestType>(s.n, -1.0), exact<TestType>(s.n, 0.7);
  for (int c = 0; c < 2; ++c) {
    b.col(c) = multiply_out(s, Eigen::Matrix<TestType, Eigen::Dynamic, 1>(want.col(c)));
    b2.col(c) = multiply_out(s, Eigen::Matrix<TestType, Eigen::Dynamic, 1>(want2.col(c)));
  }
  for (const Backend& backend : kBackends) {
    INFO(backend.name);
    SpdSolver<TestType> solver(backend.cholmod, backend.solves, false, 0);
    REQUIRE(solver.factorize(lower(s)));
    Columns x;  // no rows yet: solve_into sizes it
    REQUIRE(solver.solve_into(b, x));
    CHECK(relative_error(x, want) < 1e-10);
    // Each column as the one-column solve gives it.
    for (int c = 0; c < 2; ++c) {
      const auto one = solver.solve(b.col(c));
      CHECK(relative_error(Eigen::Matrix<TestType, Eigen::Dynamic, 1>(x.col(c)), one) < 1e-13);
    }
    // Again into the same storage, with other right-hand sides: their answers, not the last.
    REQUIRE(solver.solve_into(b2, x));
    CHECK(relative_error(x, want2) < 1e-10);
  }
}

#ifdef BLANKFLAT_HAVE_CHOLMOD
namespace {
// Whether CHOLMOD's library is mapped into this process (each test case runs in its own).
bool cholmod_loaded() {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line))
    if (line.find("libcholmod") != std::string::npos) return true;
  return false;
}
}  // namespace

TEST_CASE("numerics: SpdSolver loads SuiteSparse only for a system of kCholmodFromRows unknowns",
          "[numerics][spd]") {
  // The program starts without SuiteSparse and its BLAS; a small sheet never loads them.
  REQUIRE_FALSE(cholmod_loaded());
  const auto small = path_laplacian<double>(static_cast<int>(kCholmodFromRows) - 1, 1.0);
  SpdSolver<double> below(true, Solves::one);
  REQUIRE(below.factorize(lower(small)));
  const auto want = exact<double>(small.n, 0.4);
  CHECK(relative_error(below.solve(multiply_out(small, want)), want) < 1e-10);
  CHECK_FALSE(cholmod_loaded());
  const auto large = path_laplacian<double>(static_cast<int>(kCholmodFromRows), 1.0);
  SpdSolver<double> at(true, Solves::one);
  REQUIRE(at.factorize(lower(large)));
  CHECK(cholmod_loaded());
}
#endif

TEST_CASE("numerics: SpdSolver on two threads solves a large system to the bit as on one",
          "[numerics][spd]") {
  // 30 000 unknowns, over the 20 000 where solve_into gives each column a thread of its own.
  // The screened 1-D Laplacian (3 on the diagonal) is well conditioned at any size.
  const auto s = path_laplacian<double>(30000, 1.0);
  const auto a = lower(s);
  SpdSolver<double>::Columns want(s.n, 2), b(s.n, 2);
  want << exact<double>(s.n, 0.2), exact<double>(s.n, 1.9);
  for (int c = 0; c < 2; ++c) b.col(c) = multiply_out(s, Eigen::VectorXd(want.col(c)));
  for (const Backend& backend : kBackends) {
    INFO(backend.name);
    SpdSolver<double> one_thread(backend.cholmod, backend.solves, false, 0);
    SpdSolver<double> two_threads(backend.cholmod, backend.solves, true, 0);
    REQUIRE(one_thread.factorize(a));
    REQUIRE(two_threads.factorize(a));
    SpdSolver<double>::Columns x1, x2;
    REQUIRE(one_thread.solve_into(b, x1));
    REQUIRE(two_threads.solve_into(b, x2));
    CHECK(relative_error(x1, want) < 1e-10);
    REQUIRE(x2.rows() == x1.rows());
    CHECK((x1.array() == x2.array()).all());
    // And a second time, reusing the two threads' buffers.
    REQUIRE(two_threads.solve_into(b, x2));
    CHECK((x1.array() == x2.array()).all());
  }
}

TEMPLATE_TEST_CASE(
    "numerics: SpdSolver refactorized with new values of its pattern gives the new "
    "answer",
    "[numerics][spd]", double, Complex) {
  const auto first = grid_laplacian<TestType>(13, 12);
  auto second = grid_laplacian<TestType>(13, 12, 1.5);  // same pattern, other values
  for (auto& e : second.entries)
    if (e.row != e.col) e.value *= 0.5 + 0.01 * ((e.row + e.col) % 7);
  const auto want1 = exact<TestType>(first.n, 0.3);
  const auto want2 = exact<TestType>(first.n, 2.2);
  const auto b1 = multiply_out(first, want1);
  const auto b2 = multiply_out(second, want2);
  for (const Backend& backend : kBackends) {
    INFO(backend.name);
    SpdSolver<TestType> solver(backend.cholmod, backend.solves, false, 0);
    REQUIRE(solver.factorize(lower(first)));
    CHECK(relative_error(solver.solve(b1), want1) < 1e-10);
    REQUIRE(solver.factorize(lower(second)));
    CHECK(relative_error(solver.solve(b2), want2) < 1e-10);
    // The first matrix's factor is gone: b1 now solves the second system.
    const auto x = solver.solve(b1);
    CHECK(relative_error(multiply_out(second, x), b1) < 1e-10);
    CHECK(relative_error(x, want1) > 0.01);
    REQUIRE(solver.factorize(lower(first)));
    CHECK(relative_error(solver.solve(b1), want1) < 1e-10);
  }
}

TEMPLATE_TEST_CASE("numerics: SpdSolver factorize is false for a matrix not positive definite",
                   "[numerics][spd]", double, Complex) {
  // Each bad matrix with a positive definite one of its pattern, which the same solver must
  // then factorize and solve: a failure leaves the solver usable. Negative pivots as well as
  // zero ones: an LDL' factorization (SimplicialLDLT's, CHOLMOD's simplicial one) exists for
  // these indefinite matrices, and only its D tells that they are not positive definite.
  struct Case {
    const char* name;
    System<TestType> bad, good;
  };
  System<TestType> neumann;  // exactly singular: its last pivot is 0 in exact arithmetic
  for (const auto& e : neumann_path(40).entries) neumann.add(e.row, e.col, TestType(e.value));
  neumann.n = 40;
  const std::vector<Case> cases = {
      {"negative definite path", negated(path_laplacian<TestType>(40)),
       path_laplacian<TestType>(40)},
      // 1.5 on the diagonal: pivots 1.5, 0.83, 0.3, then negative.
      {"indefinite path", path_laplacian<TestType>(40, -0.5), path_laplacian<TestType>(40)},
      {"singular Neumann path", neumann, path_laplacian<TestType>(40)},
      {"indefinite grid", grid_laplacian<TestType>(15, 15, -3.5), grid_laplacian<TestType>(15, 15)},
      {"negative definite cube", negated(cube_laplacian<TestType>(12)),
       cube_laplacian<TestType>(12)},
      {"indefinite cube", cube_laplacian<TestType>(12, -3.0), cube_laplacian<TestType>(12)},
  };
  for (const Case& c : cases) {
    const auto want = exact<TestType>(c.good.n, 0.9);
    for (const Backend& backend : kBackends) {
      INFO(c.name << " with " << backend.name);
      SpdSolver<TestType> solver(backend.cholmod, backend.solves, false, 0);
      CHECK_FALSE(solver.factorize(lower(c.bad)));
      REQUIRE(solver.factorize(lower(c.good)));
      CHECK(relative_error(solver.solve(multiply_out(c.good, want)), want) < 1e-10);
      CHECK_FALSE(solver.factorize(lower(c.bad)));
    }
  }
}

TEST_CASE("numerics: SpdSolver keeps the caller's floating-point traps and raises none",
          "[numerics][spd]") {
  // Traps enabled around factorizations that fail. A flag the caller had raised (inexact, not
  // trapped) is still raised after.
  const int traps = FE_DIVBYZERO | FE_INVALID | FE_OVERFLOW;
  // Matrices whose factorization raises nothing in either backend: these may meet traps in
  // SimplicialLDLT too.
  std::vector<System<double>> everywhere = {negated(path_laplacian<double>(40)),
                                            path_laplacian<double>(40, -0.5),
                                            neumann_path(40),
                                            negated(cube_laplacian<double>(12)),
                                            cube_laplacian<double>(12, -3.0),
                                            cube_laplacian<double>(12)};
  // Matrices whose elimination overflows or meets a NaN: with traps enabled, only CHOLMOD's
  // factorization, which holds them, may take these.
  System<double> overflowing = path_laplacian<double>(40);
  for (auto& e : overflowing.entries)
    if (e.row + e.col == 1) e.value = 1e300;  // d(1) = 2 - 1e300 * 1e300 / 2
  System<double> nan_pivot = cube_laplacian<double>(12);
  for (auto& e : nan_pivot.entries)
    if (e.row == 100 && e.col == 100) e.value = std::numeric_limits<double>::quiet_NaN();
  std::vector<System<double>> cholmod_only = {overflowing, nan_pivot};
  for (const Backend& backend : kBackends) {
    std::vector<System<double>> matrices = everywhere;
#ifdef BLANKFLAT_HAVE_CHOLMOD
    if (backend.cholmod) matrices.insert(matrices.end(), cholmod_only.begin(), cholmod_only.end());
#endif
    for (size_t i = 0; i < matrices.size(); ++i) {
      INFO("matrix " << i << " with " << backend.name);
      const auto a = lower(matrices[i]);
      SpdSolver<double> solver(backend.cholmod, backend.solves, false, 0);
      std::feclearexcept(FE_ALL_EXCEPT);
      std::feraiseexcept(FE_INEXACT);
      feenableexcept(traps);
      solver.factorize(a);  // whether it reports the failure is the test above's
      const int traps_after = fegetexcept();
      const int raised = std::fetestexcept(FE_ALL_EXCEPT);
      fedisableexcept(FE_ALL_EXCEPT);
      std::feclearexcept(FE_ALL_EXCEPT);
      CHECK(traps_after == traps);
      CHECK((raised & traps) == 0);
      CHECK((raised & FE_INEXACT) != 0);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Orderings and patterns

TEST_CASE("numerics: elimination_order is a permutation of the vertices", "[numerics][ordering]") {
  const std::vector<std::pair<const char*, Graph>> graphs = {
      {"15 x 15 grid", grid_graph(15, 15)},
      {"star", star_graph(30)},
      {"binary tree", binary_tree(63)},
      {"path", Graph(40,
                     [] {
                       std::vector<std::pair<int, int>> e;
                       for (int v = 0; v + 1 < 40; ++v) e.emplace_back(v, v + 1);
                       return e;
                     }())},
      {"isolated vertices and one edge", Graph(10, {{2, 5}})},
      {"no edges", Graph(7, {})},
      {"one vertex", Graph(1, {})},
      {"complete graph", Graph(12,
                               [] {
                                 std::vector<std::pair<int, int>> e;
                                 for (int a = 0; a < 12; ++a)
                                   for (int b = a + 1; b < 12; ++b) e.emplace_back(a, b);
                                 return e;
                               }())},
  };
  for (const auto& [name, g] : graphs) {
    INFO(name);
    REQUIRE(g.view().vertex_count() == g.n);
    const std::vector<int> order = elimination_order(g.view());
    CHECK(is_permutation_of_vertices(order, g.n));
  }
}

TEST_CASE("numerics: elimination_order leaves a star without fill and cuts a tree's and a grid's",
          "[numerics][ordering]") {
  // Natural orders that fill badly: the star's centre and the tree's root come first.
  const Graph star = star_graph(30);
  const Graph tree = binary_tree(63);
  const Graph grid = grid_graph(15, 15);
  const auto natural = [](int n) {
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    return order;
  };
  // The counter itself: the centre first joins its 29 leaves pairwise, and the tree's leaves
  // first (children before parents, the reverse of the natural order) add nothing.
  REQUIRE(fill_of(star, natural(star.n)) == 29 * 28 / 2);
  std::vector<int> leaves_first = natural(tree.n);
  std::reverse(leaves_first.begin(), leaves_first.end());
  REQUIRE(fill_of(tree, leaves_first) == 0);
  const long tree_natural = fill_of(tree, natural(tree.n));
  REQUIRE(tree_natural > 900);
  // Minimum degree takes the star's leaves (degree 1) before its centre: no fill. AMD's
  // approximate degrees need not find the tree's perfect order, but come close to it.
  CHECK(fill_of(star, elimination_order(star.view())) == 0);
  const long tree_amd = fill_of(tree, elimination_order(tree.view()));
  INFO("tree fill: natural " << tree_natural << ", elimination_order " << tree_amd);
  CHECK(20 * tree_amd < tree_natural);
  const long grid_natural = fill_of(grid, natural(grid.n));
  const long grid_amd = fill_of(grid, elimination_order(grid.view()));
  INFO("grid fill: natural " << grid_natural << ", elimination_order " << grid_amd);
  CHECK(2 * grid_amd < grid_natural);
}

TEMPLATE_TEST_CASE("numerics: a system renumbered by elimination_order solves to the same answer",
                   "[numerics][ordering][spd]", double, Complex) {
  const int nx = 16, ny = 12;
  const auto s = grid_laplacian<TestType>(nx, ny);
  const Graph g = grid_graph(nx, ny);
  const std::vector<int> order = elimination_order(g.view());
  REQUIRE(is_permutation_of_vertices(order, s.n));
  const auto p = renumbered(s, order);
  const auto want = exact<TestType>(s.n, 1.3);
  const auto b = multiply_out(s, want);
  Eigen::Matrix<TestType, Eigen::Dynamic, 1> pb(s.n);
  for (int k = 0; k < s.n; ++k) pb[k] = b[order[k]];
  for (const Backend& backend : kBackends) {
    INFO(backend.name);
    SpdSolver<TestType> plain(backend.cholmod, backend.solves, false, 0);
    SpdSolver<TestType> ordered(backend.cholmod, backend.solves, false, 0);
    REQUIRE(plain.factorize(lower(s)));
    REQUIRE(ordered.factorize(lower(p)));
    const auto x = plain.solve(b);
    const auto y = ordered.solve(pb);
    REQUIRE(y.size() == s.n);
    Eigen::Matrix<TestType, Eigen::Dynamic, 1> back(s.n);
    for (int k = 0; k < s.n; ++k) back[order[k]] = y[k];
    CHECK(relative_error(back, want) < 1e-10);
    CHECK(relative_error(back, x) < 1e-12);
  }
}

TEMPLATE_TEST_CASE(
    "numerics: lower_pattern lays out each column as its diagonal then its larger "
    "neighbours",
    "[numerics][pattern]", double, Complex) {
  // Edges 0-1 0-3 1-2 2-3 (and vertex 4 alone), each under its smaller end.
  const std::vector<int> start = {0, 2, 3, 4, 4, 4};
  const std::vector<int> larger = {1, 3, 2, 3};
  const UpperGraph g{start, larger};
  REQUIRE(g.vertex_count() == 5);
  REQUIRE(g.edge_count() == 4);
  auto m = lower_pattern<TestType>(g);
  REQUIRE(m.rows() == 5);
  REQUIRE(m.cols() == 5);
  REQUIRE(m.isCompressed());
  REQUIRE(m.nonZeros() == 9);
  const std::vector<int> outer(m.outerIndexPtr(), m.outerIndexPtr() + 6);
  const std::vector<int> inner(m.innerIndexPtr(), m.innerIndexPtr() + 9);
  CHECK(outer == std::vector<int>{0, 3, 5, 7, 8, 9});
  CHECK(inner == std::vector<int>{0, 1, 3, 1, 2, 2, 3, 3, 4});
  // Values written through the documented indices land where a dense matrix says.
  Eigen::Matrix<TestType, 5, 5> dense = Eigen::Matrix<TestType, 5, 5>::Zero();
  for (int v = 0; v < 5; ++v) {
    m.valuePtr()[m.outerIndexPtr()[v]] = TestType(10.0 + v);
    dense(v, v) = TestType(10.0 + v);
    for (int k = start[v]; k < start[v + 1]; ++k) {
      const int index = m.outerIndexPtr()[v] + 1 + (k - start[v]);
      CHECK(m.innerIndexPtr()[index] == larger[k]);
      m.valuePtr()[index] = TestType(-1.0 - k);
      dense(larger[k], v) = TestType(-1.0 - k);
    }
  }
  CHECK(Eigen::Matrix<TestType, 5, 5>(m) == dense);
}

// ---------------------------------------------------------------------------------------------
// LuSolver

namespace {

using DenseRows = std::vector<std::vector<double>>;

/// The sparse matrix of a dense one's nonzeros, or with `pattern` of its entries where `pattern`
/// has a nonzero (zeros of `a` there stay in as explicit zeros).
LuSolver::Matrix sparse(const DenseRows& a, const DenseRows* pattern = nullptr) {
  const int n = static_cast<int>(a.size());
  std::vector<Eigen::Triplet<double, int>> t;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      if ((pattern ? (*pattern)[r][c] : a[r][c]) != 0.0) t.emplace_back(r, c, a[r][c]);
  LuSolver::Matrix m(n, n);
  m.setFromTriplets(t.begin(), t.end());
  m.makeCompressed();
  return m;
}

Eigen::VectorXd multiply(const DenseRows& a, const Eigen::VectorXd& x) {
  Eigen::VectorXd b = Eigen::VectorXd::Zero(static_cast<int>(a.size()));
  for (size_t r = 0; r < a.size(); ++r)
    for (size_t c = 0; c < a.size(); ++c) b[r] += a[r][c] * x[c];
  return b;
}

// Unsymmetric, with a zero first pivot: solvable only with pivoting. Determinant -185.
const DenseRows kA = {{0, 2, 0, 1}, {3, 1, -1, 0}, {0, 4, 5, 2}, {1, 0, 2, 6}};

}  // namespace

TEST_CASE("numerics: LuSolver solves a small unsymmetric system for a chosen exact solution",
          "[numerics][lu]") {
  const Eigen::VectorXd want = (Eigen::VectorXd(4) << 1.0, -2.0, 3.0, 0.5).finished();
  // b = A x*, by hand: 0 - 4 + 0 + 0.5, 3 - 2 - 3 + 0, 0 - 8 + 15 + 1, 1 + 0 + 6 + 3.
  const Eigen::VectorXd b = (Eigen::VectorXd(4) << -3.5, -2.0, 8.0, 10.0).finished();
  REQUIRE(multiply(kA, want) == b);
  LuSolver lu;
  REQUIRE(lu.factorize(sparse(kA)));
  Eigen::VectorXd x;
  REQUIRE(lu.solve(b, x));
  CHECK(relative_error(x, want) < 1e-12);
}

TEST_CASE("numerics: LuSolver solves an unsymmetric convection-diffusion system",
          "[numerics][lu]") {
  // Upwinded 1-D convection-diffusion: -1.3 below the diagonal, 2 on it, -0.7 above.
  const int n = 200;
  std::vector<Eigen::Triplet<double, int>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 2.0);
    if (i > 0) t.emplace_back(i, i - 1, -1.3);
    if (i + 1 < n) t.emplace_back(i, i + 1, -0.7);
  }
  LuSolver::Matrix a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  a.makeCompressed();
  const Eigen::VectorXd want = exact<double>(n, 0.6);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i)
    b[i] =
        2.0 * want[i] - (i > 0 ? 1.3 * want[i - 1] : 0.0) - (i + 1 < n ? 0.7 * want[i + 1] : 0.0);
  LuSolver lu;
  REQUIRE(lu.factorize(a));
  Eigen::VectorXd x;
  REQUIRE(lu.solve(b, x));
  CHECK(relative_error(x, want) < 1e-10);
}

TEST_CASE("numerics: LuSolver factorize is false on a singular matrix", "[numerics][lu]") {
  // A good matrix and singular ones of its pattern: row 1 twice row 0, or column 2 all zeros
  // (explicit zeros in the pattern).
  const DenseRows good = {{1, 2, 3}, {2, 5, 6}, {0, 1, 5}};  // determinant 5
  const DenseRows twice = {{1, 2, 3}, {2, 4, 6}, {0, 1, 5}};
  const DenseRows zero_column = {{1, 2, 0}, {2, 5, 0}, {0, 1, 0}};
  const Eigen::VectorXd want = (Eigen::VectorXd(3) << 2.0, -1.0, 0.25).finished();
  const Eigen::VectorXd b = multiply(good, want);
  for (const DenseRows* bad : {&twice, &zero_column}) {
    INFO((bad == &twice ? "dependent rows" : "zero column"));
    {  // on a fresh solver
      LuSolver lu;
      CHECK_FALSE(lu.factorize(sparse(*bad, &good)));
    }
    // after a good factorization of the same pattern, and then good again
    LuSolver lu;
    REQUIRE(lu.factorize(sparse(good)));
    CHECK_FALSE(lu.factorize(sparse(*bad, &good)));
    REQUIRE(lu.factorize(sparse(good)));
    Eigen::VectorXd x;
    REQUIRE(lu.solve(b, x));
    CHECK(relative_error(x, want) < 1e-12);
  }
  {  // the zero matrix of that pattern
    LuSolver lu;
    CHECK_FALSE(lu.factorize(sparse(DenseRows(3, std::vector<double>(3, 0.0)), &good)));
  }
}

TEST_CASE("numerics: LuSolver refactorized with new values of its pattern gives the new answer",
          "[numerics][lu]") {
  DenseRows other = kA;  // the same nonzeros, other values; determinant -30
  other[0][1] = -1;
  other[1][0] = 2;
  other[2][2] = 1;
  other[3][3] = 0.5;
  const Eigen::VectorXd want1 = (Eigen::VectorXd(4) << 1.0, -2.0, 3.0, 0.5).finished();
  const Eigen::VectorXd want2 = (Eigen::VectorXd(4) << -4.0, 0.5, 1.5, 2.0).finished();
  const Eigen::VectorXd b1 = multiply(kA, want1);
  const Eigen::VectorXd b2 = multiply(other, want2);
  LuSolver lu;
  Eigen::VectorXd x;
  REQUIRE(lu.factorize(sparse(kA)));
  REQUIRE(lu.solve(b1, x));
  CHECK(relative_error(x, want1) < 1e-12);
  REQUIRE(lu.factorize(sparse(other)));
  REQUIRE(lu.solve(b2, x));
  CHECK(relative_error(x, want2) < 1e-12);
  // b1 now solves the other system, not the first.
  REQUIRE(lu.solve(b1, x));
  CHECK(relative_error(multiply(other, x), b1) < 1e-12);
  CHECK(relative_error(x, want1) > 0.01);
  REQUIRE(lu.factorize(sparse(kA)));
  REQUIRE(lu.solve(b1, x));
  CHECK(relative_error(x, want1) < 1e-12);
}

TEST_CASE("numerics: LuSolver solve is false when the result is not finite", "[numerics][lu]") {
  LuSolver lu;
  REQUIRE(lu.factorize(sparse(kA)));
  Eigen::VectorXd x;
  Eigen::VectorXd b = (Eigen::VectorXd(4) << -3.5, -2.0, 8.0, 10.0).finished();
  REQUIRE(lu.solve(b, x));
  b[2] = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(lu.solve(b, x));
  b[2] = std::numeric_limits<double>::infinity();
  CHECK_FALSE(lu.solve(b, x));
  // Finite b, overflowing x: the entries of 1e-300 make x about 1e300 / 1e-300.
  LuSolver tiny;
  REQUIRE(tiny.factorize(sparse({{1e-300, 0}, {0, 1e-300}})));
  CHECK_FALSE(tiny.solve((Eigen::VectorXd(2) << 1e300, 1.0).finished(), x));
  CHECK(tiny.solve((Eigen::VectorXd(2) << 1.0, 2.0).finished(), x));
}
