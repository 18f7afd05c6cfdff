// The module of SuiteSparse's factorizations (sparse_module.hpp says why it is one): CHOLMOD
// through Eigen's CholmodSupport, UMFPACK through its UmfPackSupport.

#include "sparse_module.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <cfenv>
#include <cmath>
#include <memory>
#include <type_traits>

#include "core/two_threads.hpp"

namespace blankflat::numerics {

namespace {

/// Eigen's CHOLMOD decomposition, with solves that reuse their result and workspace
/// (cholmod_solve2) where Eigen's allocate them afresh: flatten's release solves dozens of times
/// with one factor, and first touches of fresh pages cost as much as the solve on large sheets.
template <class Matrix>
class Cholmod : public Eigen::CholmodDecomposition<Matrix, Eigen::Lower> {
 public:
  Cholmod() = default;
  Cholmod(const Cholmod&) = delete;
  Cholmod& operator=(const Cholmod&) = delete;
  ~Cholmod() {
    drop(main_, this->cholmod());
    if (second_) {
      drop(*second_, second_->common);
      cholmod_finish(&second_->common);
    }
  }
  /// Both columns in one pass over the factor, or, with `two_threads` on a large system, one
  /// column on each of two threads: each solve reads the whole factor, and one core alone
  /// cannot read it as fast as two. Measured with bench_flatten, the release's solves: 1.04 to
  /// 1.08 s in one pass and 0.93 to 0.99 s on two threads on the 1M-triangle fender (19 million
  /// factor entries), 0.16 to 0.17 s and 0.145 to 0.15 s on the 250 000-triangle floor.
  bool solve_into(const Eigen::Matrix<double, Eigen::Dynamic, 2>& b,
                  Eigen::Matrix<double, Eigen::Dynamic, 2>& x, bool two_threads) const {
    constexpr Eigen::Index kTwoThreadRows = 20000;  // below, a solve takes about a millisecond
    x.resize(b.rows(), 2);
    cholmod_common& common = const_cast<Cholmod*>(this)->cholmod();
    if (!two_threads || b.rows() < kTwoThreadRows) return solve_columns(b, 0, 2, x, main_, common);
    if (!second_) {
      second_ = std::make_unique<Workspace>();
      cholmod_start(&second_->common);
    }
    bool first_solved = false, second_solved = false;
    run_beside(
        true, [&] { first_solved = solve_columns(b, 0, 1, x, main_, common); },
        [&] { second_solved = solve_columns(b, 1, 1, x, *second_, second_->common); });
    return first_solved && second_solved;
  }

  /// Whether every pivot of a simplicial LDL' factor is positive. There CHOLMOD refuses only a
  /// zero pivot (its LL' and supernodal factors refuse any that is not positive), so an
  /// indefinite or negative definite matrix would pass as positive definite. Quiet comparisons:
  /// a NaN pivot raises nothing.
  bool pivots_positive() const {
    const cholmod_factor* factor = this->m_cholmodFactor;
    if (factor == nullptr || factor->is_super || factor->is_ll) return true;
    const auto* column_start = static_cast<const int*>(factor->p);
    const auto* values = static_cast<const double*>(factor->x);
    const int stride = factor->xtype == CHOLMOD_COMPLEX ? 2 : 1;  // the real part of (re, im)
    for (std::size_t j = 0; j < factor->n; ++j) {
      // A column's diagonal entry, the pivot, comes first.
      if (!std::isgreater(values[stride * column_start[j]], 0.0)) return false;
    }
    return true;
  }

 private:
  /// A solve's result and workspace, kept from one solve to the next.
  struct Buffers {
    cholmod_dense *x = nullptr, *y = nullptr, *e = nullptr;
  };
  struct Workspace : Buffers {
    cholmod_common common;
  };
  static void drop(Buffers& b, cholmod_common& common) {
    for (cholmod_dense** d : {&b.x, &b.y, &b.e})
      if (*d) cholmod_free_dense(d, &common);
  }

  /// Solves columns first .. first + count - 1 of b into the same columns of x (sized).
  bool solve_columns(const Eigen::Matrix<double, Eigen::Dynamic, 2>& b, int first, int count,
                     Eigen::Matrix<double, Eigen::Dynamic, 2>& x, Buffers& buffers,
                     cholmod_common& common) const {
    cholmod_dense rhs{};
    rhs.nrow = rhs.d = static_cast<std::size_t>(b.rows());
    rhs.ncol = static_cast<std::size_t>(count);
    rhs.nzmax = rhs.nrow * rhs.ncol;
    rhs.x = const_cast<double*>(b.data() + first * b.rows());
    rhs.xtype = CHOLMOD_REAL;
    rhs.dtype = CHOLMOD_DOUBLE;
    if (!cholmod_solve2(CHOLMOD_A, this->m_cholmodFactor, &rhs, nullptr, &buffers.x, nullptr,
                        &buffers.y, &buffers.e, &common))
      return false;
    std::copy_n(static_cast<const double*>(buffers.x->x), count * b.rows(),
                x.data() + first * b.rows());
    return true;
  }

  mutable Buffers main_;
  mutable std::unique_ptr<Workspace> second_;  // the second thread's, made on first use
};

template <class Scalar>
class CholmodFactorOf final : public CholmodFactor<Scalar> {
 public:
  using typename CholmodFactor<Scalar>::Matrix;
  using typename CholmodFactor<Scalar>::Vector;
  using typename CholmodFactor<Scalar>::Columns;

  CholmodFactorOf(Solves solves, bool two_threads) : two_threads_(two_threads) {
    cholmod_common& c = cholmod_.cholmod();
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_NATURAL;
    // Measured for flatten's initial graph (a complex factor): simplicial twice as fast at 13k
    // vertices (47 flops per factor entry), supernodal 1.45x faster at 126k (158 flops per
    // entry); CHOLMOD's automatic choice with the switch between the two. The repeated solves
    // of flatten's release are faster with the simplicial factor at every size measured.
    c.supernodal = solves == Solves::one ? CHOLMOD_AUTO : CHOLMOD_SIMPLICIAL;
    c.supernodal_switch = 100;
  }

  bool factorize(const Matrix& a) override {
    if (!analysed_) cholmod_.analyzePattern(a);
    analysed_ = true;
    // CHOLMOD divides by a pivot before it knows the pivot is not positive, and then reports
    // the failure; floating-point traps the caller enabled would stop the process there
    // instead (fuzz_flatten). They are held for the factorization and restored, unraised.
    std::fenv_t caller;
    std::feholdexcept(&caller);
    cholmod_.factorize(a);
    const bool positive = cholmod_.info() == Eigen::Success && cholmod_.pivots_positive();
    std::fesetenv(&caller);
    return positive;
  }

  Vector solve(const Vector& b) const override { return cholmod_.solve(b); }

  bool solve_into(const Columns& b, Columns& x) const override {
    if constexpr (std::is_same_v<Scalar, double>) {
      return cholmod_.solve_into(b, x, two_threads_);
    } else {  // no reusing solve for complex factors: no caller solves with one repeatedly
      x = cholmod_.solve(b);
      return true;
    }
  }

 private:
  Cholmod<Matrix> cholmod_;
  bool analysed_ = false;
  bool two_threads_ = false;
};

class UmfpackFactorOf final : public UmfpackFactor {
 public:
  UmfpackFactorOf() {
    // No iterative refinement: Newton's next residual corrects what it would, and it doubled
    // the time of a solve (measured: 11 ms to 2.5 ms at 30 000 unknowns).
    lu_.umfpackControl()(UMFPACK_IRSTEP) = 0;
  }
  bool factorize(const Matrix& a) override {
    if (!analysed_) lu_.analyzePattern(a);
    analysed_ = true;
    lu_.factorize(a);
    return lu_.info() == Eigen::Success;
  }
  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const override {
    x = lu_.solve(b);
    return lu_.info() == Eigen::Success && x.allFinite();
  }

 private:
  Eigen::UmfPackLU<Matrix> lu_;
  bool analysed_ = false;
};

const SparseModule kModule{
    [](Solves solves, bool two_threads) -> std::unique_ptr<CholmodFactor<double>> {
      return std::make_unique<CholmodFactorOf<double>>(solves, two_threads);
    },
    [](Solves solves) -> std::unique_ptr<CholmodFactor<std::complex<double>>> {
      return std::make_unique<CholmodFactorOf<std::complex<double>>>(solves, false);
    },
    []() -> std::unique_ptr<UmfpackFactor> { return std::make_unique<UmfpackFactorOf>(); }};

}  // namespace

}  // namespace blankflat::numerics

extern "C" const blankflat::numerics::SparseModule* blankflat_sparse_module() {
  return &blankflat::numerics::kModule;
}
