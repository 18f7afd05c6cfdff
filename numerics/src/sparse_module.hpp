#pragma once
// Internal to numerics/: SuiteSparse's factorizations (CHOLMOD, UMFPACK) live in a module of
// their own, libblankflat_sparse.so, loaded the first time a system needs them. SuiteSparse
// brings BLAS, LAPACK, OpenBLAS and an OpenMP runtime, whose loading and binding every start of
// the program paid (about 8 ms of a 0.1 s run on a small bracket) though small sheets never
// need them: Eigen's SimplicialLDLT factors those as fast.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <complex>
#include <memory>

#include "numerics/lu_solver.hpp"
#include "numerics/spd_solver.hpp"

namespace blankflat::numerics {

/// A CHOLMOD factorization (see SpdSolver, which holds one).
template <class Scalar>
class CholmodFactor {
 public:
  using Matrix = typename SpdSolver<Scalar>::Matrix;
  using Vector = typename SpdSolver<Scalar>::Vector;
  using Columns = typename SpdSolver<Scalar>::Columns;
  virtual ~CholmodFactor() = default;
  /// Analyses the pattern on the first call. False unless positive definite.
  virtual bool factorize(const Matrix& a) = 0;
  virtual Vector solve(const Vector& b) const = 0;
  virtual bool solve_into(const Columns& b, Columns& x) const = 0;
};

/// An UMFPACK factorization (see LuSolver).
class UmfpackFactor {
 public:
  using Matrix = LuSolver::Matrix;
  virtual ~UmfpackFactor() = default;
  /// Analyses the pattern on the first call. False when singular.
  virtual bool factorize(const Matrix& a) = 0;
  virtual bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const = 0;
};

/// What the module offers.
struct SparseModule {
  std::unique_ptr<CholmodFactor<double>> (*real_cholmod)(Solves solves, bool two_threads);
  std::unique_ptr<CholmodFactor<std::complex<double>>> (*complex_cholmod)(Solves solves);
  std::unique_ptr<UmfpackFactor> (*umfpack)();
};

/// The module, loaded on the first call (and then the process's OpenMP policy applied to the
/// runtime it brings, see openmp_regions.hpp); nullptr when the library was built without
/// SuiteSparse or the module cannot be loaded, and then Eigen's factorizations serve.
const SparseModule* sparse_module();

/// For sparse_module(): applies the OpenMP policy asked for, if any, through `handle`'s symbols.
void apply_openmp_policy(void* handle);

}  // namespace blankflat::numerics
