#include "numerics/spd_solver.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cfenv>
#include <type_traits>

#ifdef BLANKFLAT_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

namespace blankflat::numerics {

namespace {

#ifdef BLANKFLAT_HAVE_CHOLMOD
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
    for (cholmod_dense** d : {&x_, &y_, &e_})
      if (*d) cholmod_free_dense(d, &this->cholmod());
  }
  bool solve_into(const Eigen::Matrix<double, Eigen::Dynamic, 2>& b,
                  Eigen::Matrix<double, Eigen::Dynamic, 2>& x) const {
    cholmod_dense rhs{};
    rhs.nrow = rhs.d = static_cast<std::size_t>(b.rows());
    rhs.ncol = 2;
    rhs.nzmax = rhs.nrow * 2;
    rhs.x = const_cast<double*>(b.data());
    rhs.xtype = CHOLMOD_REAL;
    rhs.dtype = CHOLMOD_DOUBLE;
    if (!cholmod_solve2(CHOLMOD_A, this->m_cholmodFactor, &rhs, nullptr, &x_, nullptr, &y_, &e_,
                        &const_cast<Cholmod*>(this)->cholmod()))
      return false;
    x.resize(b.rows(), 2);
    std::copy_n(static_cast<const double*>(x_->x), 2 * b.rows(), x.data());
    return true;
  }

 private:
  mutable cholmod_dense *x_ = nullptr, *y_ = nullptr, *e_ = nullptr;
};
#endif

}  // namespace

template <class Scalar>
struct SpdSolver<Scalar>::Impl {
  using Ldlt = Eigen::SimplicialLDLT<Matrix, Eigen::Lower, Eigen::NaturalOrdering<int>>;
  bool analysed = false;
#ifdef BLANKFLAT_HAVE_CHOLMOD
  std::unique_ptr<Cholmod<Matrix>> cholmod;
#else
  std::unique_ptr<Ldlt> cholmod;  // never set
#endif
  std::unique_ptr<Ldlt> ldlt;
};

template <class Scalar>
SpdSolver<Scalar>::SpdSolver(bool want_cholmod, Solves solves) : impl_(std::make_unique<Impl>()) {
#ifdef BLANKFLAT_HAVE_CHOLMOD
  if (want_cholmod) {
    impl_->cholmod = std::make_unique<Cholmod<Matrix>>();
    cholmod_common& c = impl_->cholmod->cholmod();
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_NATURAL;
    // Measured for flatten's initial graph (a complex factor): simplicial twice as fast at 13k
    // vertices (47 flops per factor entry), supernodal 1.45x faster at 126k (158 flops per
    // entry); CHOLMOD's automatic choice with the switch between the two. The repeated solves
    // of flatten's release are faster with the simplicial factor at every size measured.
    c.supernodal = solves == Solves::one ? CHOLMOD_AUTO : CHOLMOD_SIMPLICIAL;
    c.supernodal_switch = 100;
  }
#else
  (void)want_cholmod;
  (void)solves;
#endif
  if (!impl_->cholmod) impl_->ldlt = std::make_unique<typename Impl::Ldlt>();
}

template <class Scalar>
SpdSolver<Scalar>::~SpdSolver() = default;

template <class Scalar>
bool SpdSolver<Scalar>::factorize(const Matrix& a) {
  Impl& m = *impl_;
  if (m.cholmod) {
    if (!m.analysed) m.cholmod->analyzePattern(a);
    m.analysed = true;
    // CHOLMOD divides by a pivot before it knows the pivot is not positive, and then reports
    // the failure; floating-point traps the caller enabled would stop the process there
    // instead (fuzz_flatten). They are held for the factorization and restored, unraised.
    std::fenv_t caller;
    std::feholdexcept(&caller);
    m.cholmod->factorize(a);
    std::fesetenv(&caller);
    return m.cholmod->info() == Eigen::Success;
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
#ifdef BLANKFLAT_HAVE_CHOLMOD
  if (impl_->cholmod) {
    if constexpr (std::is_same_v<Scalar, double>) {
      return impl_->cholmod->solve_into(b, x);
    } else {  // no reusing solve for complex factors: no caller solves with one repeatedly
      x = impl_->cholmod->solve(b);
      return true;
    }
  }
#endif
  x = impl_->ldlt->solve(b);
  return true;
}

template class SpdSolver<double>;
template class SpdSolver<std::complex<double>>;

}  // namespace blankflat::numerics
