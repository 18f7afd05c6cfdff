#pragma once
// The two releases of the initial layout (paper eq. 16-18): the paper's Newton-Raphson
// (newton_release.cpp) and blankflat's L-BFGS over a constant metric (lbfgs_release.cpp), with
// the settings and bookkeeping they share.

#include <functional>
#include <memory>
#include <utility>

#include "element_mesh.hpp"
#include "elements.hpp"
#include "flatten/flatten.hpp"
#include "numerics/spd_solver.hpp"

namespace blankflat::flatten_detail {

/// How a release ended.
struct Release {
  bool converged = false;
  int iterations = 0;
};

/// What a release aims for and reports to: the paper's omega and precisions (or the standard
/// mode's), the iteration cap, the two vertices held against rigid motion, the progress call.
struct ReleaseSettings {
  double relaxation = 1.0;
  double displacement_tolerance = 0.0;
  double force_tolerance = 0.0;
  int max_iterations = 0;
  std::pair<int, int> anchors;
  const std::function<void(const IterationInfo&)>* progress = nullptr;
};

/// Bookkeeping shared by both releases: the eq. 17/18 norms, history, progress, criteria.
class Monitor {
 public:
  Monitor(const ElementMesh& s, const ReleaseSettings& set, FlatResult& result)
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
/// `cholmod` asks for CHOLMOD. Ends early, unconverged, when a step cannot be solved.
Release newton_release(const ElementMesh& s, Elements& el, bool cholmod, const Material& mat,
                       const ReleaseSettings& set, Layout& X, FlatResult& result);

/// The metric of blankflat's release: the stiffness of one displacement component averaged over
/// the in-plane directions, which neither the element rotations nor the coupling of x and y
/// touch. An element stiffens u_x by d11 along x and d33 along y (d11 = (2 mu + lambda) h and
/// d33 = mu h in plane stress); the average over rotations is (d11 + d33) / 2 in every
/// direction, so the metric is (d11 + d33) A |grad u|^2 / 4 per element, a real Laplacian shared
/// by x and y and held at the anchor against translation. Measured against d11 alone: 23 instead
/// of 32 iterations on the 30k-triangle fender, 19 instead of 25 on the 250k floor, at the same
/// tolerance. It depends on the 3D sheet only, so it is factorized once, and can be while the
/// initial graph is solved. Null when it is not positive definite.
std::unique_ptr<numerics::SpdSolver<double>> factorize_metric(const ElementMesh& s,
                                                              const Elements& el,
                                                              const Material& mat, int anchor,
                                                              bool cholmod);

/// blankflat's release: the same equilibrium (internal forces of co-rotated CST elements with
/// best-fit rotations, which are exactly the gradient of the co-rotated elastic energy), reached
/// by L-BFGS over the metric above (a sixteenth of the work of refactorizing the paper's
/// 2n x 2n stiffness every step). What the metric leaves out (the rotations, the direction
/// dependence of the stiffness and the coupling of x and y), L-BFGS learns. Steps are cut back
/// until the energy decreases (Armijo) and never flip a triangle.
/// Ends early, unconverged, when no descent is left or the metric cannot be solved.
Release lbfgs_release(const ElementMesh& s, Elements& el, const numerics::SpdSolver<double>& metric,
                      const Material& mat, const ReleaseSettings& set, Layout& X,
                      FlatResult& result);

}  // namespace blankflat::flatten_detail
