// blankflat's release: L-BFGS over the rotation-free part of the stiffness.

#include <algorithm>
#include <vector>

#include "patterns.hpp"
#include "release.hpp"

namespace blankflat::flatten_detail {

using numerics::Solves;
using numerics::SpdSolver;

std::unique_ptr<SpdSolver<double>> factorize_metric(const ElementMesh& s, const Elements& el,
                                                    const Material& mat, int anchor, bool cholmod) {
  VertexPattern<double> pattern(s);
  const double half_modulus = 0.25 * (mat.d11 + mat.d33);
  for (int t = 0; t < s.m(); ++t) {
    const auto& g = el.grad[t];
    const Eigen::Matrix3d M = el.volume[t] * half_modulus * (g.transpose() * g);
    pattern.add_element(t, s.F[t], M);
  }
  pattern.add_diagonal(anchor, pattern.mean_diagonal());
  auto solver = std::make_unique<SpdSolver<double>>(cholmod, Solves::many, el.two_threads);
  if (!solver->factorize(pattern.matrix)) return nullptr;
  return solver;
}

Release lbfgs_release(const ElementMesh& s, Elements& el, const SpdSolver<double>& metric,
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
    double step = safe_step(s, el, X, d, set.relaxation);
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

}  // namespace blankflat::flatten_detail
