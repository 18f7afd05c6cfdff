// Initial planar graph (paper eq. 1-8).

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "layouts.hpp"

namespace blankflat::flatten_detail {

using numerics::SpdSolver;

namespace {

/// A patch of triangles around the vertex nearest the centroid, unfolded across its edges so
/// that every patch triangle keeps its 3D shape: each added triangle brings one new vertex.
std::vector<std::pair<int, Eigen::Vector2d>> unfold_region(const ElementMesh& s) {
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
Eigen::Matrix3cd intrinsic_block(const ElementMesh& s, int t) {
  Eigen::Matrix3cd k = Eigen::Matrix3cd::Zero();
  const LocalTriangle& r = s.ref[t];
  const Eigen::Vector2d q[3] = {{0.0, 0.0}, {r.a, 0.0}, {r.b, r.c}};  // counter-clockwise
  for (int c = 0; c < 3; ++c) {
    const Eigen::Vector2d e2 = q[(c + 1) % 3] - q[c], e3 = q[(c + 2) % 3] - q[c];
    const double l2 = e2.squaredNorm();
    const Complex w(e2.dot(e3) / l2, cross2(e2, e3) / l2);
    Eigen::RowVector3cd row;
    row(c) = w - 1.0;
    row((c + 1) % 3) = -w;
    row((c + 2) % 3) = 1.0;
    k.noalias() += s.weight[t] * row.adjoint() * row;
  }
  return k;
}

double real_area_ratio(const ElementMesh& s, const Layout& X) {
  double a3 = 0.0, a2 = 0.0;
  for (int t = 0; t < s.m(); ++t) {
    if (!s.real[t]) continue;
    const auto& f = s.F[t];
    a3 += s.ref[t].area();
    a2 += 0.5 * cross2(X.row(f[1]) - X.row(f[0]), X.row(f[2]) - X.row(f[0]));
  }
  return a3 / a2;
}

}  // namespace

std::pair<int, int> far_pair(const ElementMesh& s) {
  const Eigen::RowVector3d centre = s.V.colwise().mean();
  int a = 0, b = 0;
  (s.V.rowwise() - centre).rowwise().squaredNorm().maxCoeff(&a);
  (s.V.rowwise() - s.V.row(a)).rowwise().squaredNorm().maxCoeff(&b);
  return {a, b};
}

void scale_to_area(const ElementMesh& s, Layout& X) {
  const double ratio = real_area_ratio(s, X);
  if (!(ratio > 0) || !std::isfinite(ratio)) return;  // a degenerate start; the FEM sorts it out
  const Eigen::RowVector2d c = X.colwise().mean();
  X = ((X.rowwise() - c) * std::sqrt(ratio)).rowwise() + c;
}

Layout initial_graph(const ElementMesh& s, VertexPattern<Complex>& pattern,
                     SpdSolver<Complex>& solver, InitialConstraint constraint) {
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

}  // namespace blankflat::flatten_detail
