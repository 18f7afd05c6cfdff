// The fallback layout: Tutte's embedding of the sheet.

#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/error.hpp"
#include "layouts.hpp"
#include "mesh/topology.hpp"

namespace blankflat::flatten_detail {

Layout convex_layout(const TriMesh& mesh, const ElementMesh& s, bool cholmod) {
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
  Layout rhs = Layout::Zero(nu, 2);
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
  if (nu > 0) {  // else every vertex is on the circle
    SpMat L(nu, nu);
    L.setFromTriplets(entries.begin(), entries.end());
    // The interior vertices keep the sheet's fill-reducing order, which the solver keeps too.
    numerics::SpdSolver<double> solver(cholmod, numerics::Solves::one);
    Layout inside;
    if (!solver.factorize(L) || !solver.solve_into(rhs, inside) || !all_finite(inside))
      throw Error(
          "flatten: the fallback layout (Tutte's embedding) could not be solved; the mesh may "
          "have near-degenerate triangles",
          ErrorCode::bad_mesh);
    for (int v = 0; v < s.n(); ++v)
      if (unknown[v] >= 0) X.row(v) = inside.row(unknown[v]);
  }
  scale_to_area(s, X);
  return X;
}

}  // namespace blankflat::flatten_detail
