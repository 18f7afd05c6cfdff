#pragma once
// Sparse symmetric positive definite solves: CHOLMOD when the library was built with it and the
// caller asks for it, else Eigen's SimplicialLDLT. The symbolic analysis is done once per
// pattern, and factorizations keep the matrix's own numbering of the unknowns: number them in a
// fill-reducing order first (see elimination_order).

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <complex>
#include <memory>

namespace blankflat::numerics {

/// How a factor will be used, which decides CHOLMOD's kind of factor.
enum class Solves {
  one,   ///< one solve: the supernodal factor, faster to compute, where its blocks are large
  many,  ///< dozens of solves: the simplicial factor, whose solves are faster
};

/// Systems with fewer unknowns than this go to SimplicialLDLT even when CHOLMOD is asked for:
/// it factors them about as fast, and they then never load SuiteSparse (see SpdSolver()).
inline constexpr Eigen::Index kCholmodFromRows = 10000;

/// Factorizes and solves A x = b for sparse A given by its lower triangle (column-major), with
/// real or complex (Hermitian) entries. Instantiated for double and std::complex<double>.
/// Floating-point traps the caller enabled stay enabled except inside a CHOLMOD factorization,
/// where they are held and restored unraised. Failures are reported by the return values; only
/// allocation throws.
template <class Scalar>
class SpdSolver {
 public:
  using Matrix = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  /// Two right-hand sides or solutions at once (for example x and y of a plane layout).
  using Columns = Eigen::Matrix<Scalar, Eigen::Dynamic, 2>;

  /// Uses CHOLMOD when `want_cholmod`, the system has `cholmod_from_rows` unknowns or more and
  /// the library has it (SuiteSparse is loaded then, on the first such system of the process),
  /// else SimplicialLDLT (which ignores `solves`). With `two_threads`, solve_into solves a large
  /// real system's two columns at once on two threads (with CHOLMOD; the results are the same
  /// to the bit).
  SpdSolver(bool want_cholmod, Solves solves, bool two_threads = false,
            Eigen::Index cholmod_from_rows = kCholmodFromRows);
  ~SpdSolver();
  SpdSolver(const SpdSolver&) = delete;
  SpdSolver& operator=(const SpdSolver&) = delete;

  /// Factorizes `a`; the first call also analyses its pattern, which every later `a` must
  /// share. False when `a` is not positive definite.
  bool factorize(const Matrix& a);

  /// A^-1 b with the last factor.
  Vector solve(const Vector& b) const;

  /// x = A^-1 b for two columns at once, into x's storage where it can (with CHOLMOD and a
  /// real matrix, its result and workspace are kept from one call to the next). False if the
  /// solve failed.
  bool solve_into(const Columns& b, Columns& x) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

extern template class SpdSolver<double>;
extern template class SpdSolver<std::complex<double>>;

}  // namespace blankflat::numerics
