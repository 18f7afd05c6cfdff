// UMFPACK, from the sparse module (sparse_module.hpp), or else Eigen's SparseLU, behind a header
// that names neither.

#include "numerics/lu_solver.hpp"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseLU>

#include "sparse_module.hpp"

namespace blankflat::numerics {

struct LuSolver::Impl {
  std::unique_ptr<UmfpackFactor> umfpack;  // when the module loads
  Eigen::SparseLU<Matrix, Eigen::COLAMDOrdering<int>> lu;
  bool analysed = false;
};

LuSolver::LuSolver() : impl_(std::make_unique<Impl>()) {
  if (const SparseModule* module = sparse_module()) impl_->umfpack = module->umfpack();
}
LuSolver::~LuSolver() = default;

bool LuSolver::factorize(const Matrix& a) {
  if (impl_->umfpack) return impl_->umfpack->factorize(a);
  if (!impl_->analysed) {
    impl_->lu.analyzePattern(a);
    impl_->analysed = true;
  }
  impl_->lu.factorize(a);
  return impl_->lu.info() == Eigen::Success;
}

bool LuSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const {
  if (impl_->umfpack) return impl_->umfpack->solve(b, x);
  x = impl_->lu.solve(b);
  return impl_->lu.info() == Eigen::Success && x.allFinite();
}

}  // namespace blankflat::numerics
