#pragma once
// The release's element kernels over the whole sheet (co-rotated constant-strain triangles,
// paper eq. 9-15): internal forces and energy, the stiffness of eq. 16, the flip-free step and
// the flip count; and the layout arithmetic the releases share. One triangle's geometry is in
// triangle_geometry.hpp.

#include <Eigen/Core>
#include <vector>

#include "core/two_threads.hpp"
#include "element_mesh.hpp"
#include "patterns.hpp"

namespace blankflat::flatten_detail {

/// Calls body(begin, end) over [0, count): in two halves on two threads when `two_threads`
/// (see run_beside), else in one piece. `body` must not throw.
template <class Body>
void split_range(int count, bool two_threads, const Body& body) {
  if (!two_threads) return body(0, count);
  const int half = count / 2;
  run_beside(
      true, [&] { body(0, half); }, [&] { body(half, count); });
}

struct Material {
  double d11, d12, d33;  // plane-stress elasticity matrix D, times the thickness h
};

struct Elements {
  std::vector<Eigen::Matrix<double, 2, 3>> grad;  // shape-function gradients in the local frame
  std::vector<double> volume;                     // A * weight (times h via Material)
  std::vector<Eigen::Vector2d> rot;               // co-rotation (cos, sin) of the current step
  std::vector<Eigen::Vector4d> stress;            // h A R sigma of the current step (column-major)
  std::vector<double> energy;                     // per element, summed in a fixed order
  std::vector<int> first, corner;                 // vertex -> (triangle * 3 + corner) incidence
  bool two_threads = false;                       // the kernels below split their loops in two
};

/// Shape-function gradients, weights and the vertex-to-corner incidence of the sheet's
/// current rest shapes; the per-step fields sized, unset. With `parallel`, a large sheet's
/// kernels run on two threads (the results are the same to the bit).
Elements make_elements(const ElementMesh& s, bool parallel);

/// Internal forces at X (gradient of the co-rotated CST energy with the rotations frozen) and
/// the elastic energy. `edge_frames` takes each element's rotation from its first edge, as the
/// paper does; otherwise the best-fit rotation (polar decomposition of the deformation gradient).
/// Element stresses first, then a gather per vertex: no scattered writes, so either loop can
/// be split across threads without changing the result.
double internal_forces(const ElementMesh& s, Elements& el, const Material& mat, bool edge_frames,
                       const Layout& X, Layout& f);

/// Global stiffness of eq. 16: element stiffness B^T D B h A (eq. 10) in each element's
/// co-rotated frame. For an isotropic material that is the stiffness built from the rotated
/// gradients, so no explicit T^T k T product is needed.
void assemble_stiffness(const ElementMesh& s, const Elements& el, const Material& mat,
                        Pattern& pattern);

/// Largest step in (0, limit] along D that keeps every counter-clockwise triangle
/// counter-clockwise, with a margin: the first root of its signed area, a quadratic in the step.
double safe_step(const ElementMesh& s, const Elements& el, const Layout& X, const Layout& D,
                 double limit);

/// Number of triangles of X that are clockwise or collapsed.
int flipped(const ElementMesh& s, const Layout& X);

/// Interleaved degrees of freedom (x0 y0 x1 y1 ...) of the paper's 2n x 2n system, to and
/// from a layout.
inline Layout from_dofs(const Eigen::VectorXd& x) {
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>>(
      x.data(), x.size() / 2, 2);
}
inline Eigen::VectorXd to_dofs(const Layout& X) {
  Eigen::VectorXd x(2 * X.rows());
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>>(x.data(), X.rows(), 2) = X;
  return x;
}

inline double dot(const Layout& a, const Layout& b) { return (a.array() * b.array()).sum(); }

}  // namespace blankflat::flatten_detail
