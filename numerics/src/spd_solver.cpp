#include "numerics/spd_solver.hpp"

#include <Eigen/SparseCholesky>
#include <memory>

#include "sparse_module.hpp"

namespace blankflat::numerics {

template <class Scalar>
struct SpdSolver<Scalar>::Impl {
  using Ldlt = Eigen::SimplicialLDLT<Matrix, Eigen::Lower, Eigen::NaturalOrdering<int>>;
  bool want_cholmod = false;
  Solves solves = Solves::one;
  bool two_threads = false;
  Eigen::Index cholmod_from_rows = 0;
  bool analysed = false;
  std::unique_ptr<CholmodFactor<Scalar>> cholmod;  // chosen at the first factorization
  std::unique_ptr<Ldlt> ldlt;

  // CHOLMOD where it was asked for, the system is large enough and the module loads.
  void choose(Eigen::Index rows) {
    const SparseModule* module =
        want_cholmod && rows >= cholmod_from_rows ? sparse_module() : nullptr;
    if (module == nullptr) {
      ldlt = std::make_unique<Ldlt>();
    } else if constexpr (std::is_same_v<Scalar, double>) {
      cholmod = module->real_cholmod(solves, two_threads);
    } else {
      cholmod = module->complex_cholmod(solves);
    }
  }
};

template <class Scalar>
SpdSolver<Scalar>::SpdSolver(bool want_cholmod, Solves solves, bool two_threads,
                             Eigen::Index cholmod_from_rows)
    : impl_(std::make_unique<Impl>()) {
  impl_->want_cholmod = want_cholmod;
  impl_->solves = solves;
  impl_->two_threads = two_threads;
  impl_->cholmod_from_rows = cholmod_from_rows;
}

template <class Scalar>
SpdSolver<Scalar>::~SpdSolver() = default;

template <class Scalar>
bool SpdSolver<Scalar>::factorize(const Matrix& a) {
  Impl& m = *impl_;
  if (!m.analysed) m.choose(a.rows());
  if (m.cholmod) {
    m.analysed = true;
    return m.cholmod->factorize(a);
  }
  if (!m.analysed) m.ldlt->analyzePattern(a);
  m.analysed = true;
  m.ldlt->factorize(a);
  return m.ldlt->info() == Eigen::Success && (m.ldlt->vectorD().real().array() > 0).all();
}

template <class Scalar>
typename SpdSolver<Scalar>::Vector SpdSolver<Scalar>::solve(const Vector& b) const {
  if (impl_->cholmod) return impl_->cholmod->solve(b);
  return impl_->ldlt->solve(b);
}

template <class Scalar>
bool SpdSolver<Scalar>::solve_into(const Columns& b, Columns& x) const {
  if (impl_->cholmod) return impl_->cholmod->solve_into(b, x);
  x = impl_->ldlt->solve(b);
  return true;
}

template class SpdSolver<double>;
template class SpdSolver<std::complex<double>>;

}  // namespace blankflat::numerics
