// The paper's release: Newton-Raphson with the co-rotated stiffness.

#include "patterns.hpp"
#include "release.hpp"

namespace blankflat::flatten_detail {

using numerics::Solves;
using numerics::SpdSolver;

Release newton_release(const ElementMesh& s, Elements& el, bool cholmod, const Material& mat,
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
    const double step = safe_step(s, el, X, D, set.relaxation);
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

}  // namespace blankflat::flatten_detail
