#pragma once
// Geometry of one constant-strain triangle, shared by the flattening and its figures.
// Internal to flatten/: not part of the library's interface.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "core/geometry.hpp"
#include "core/rest_shape.hpp"

namespace blankflat::flatten_detail {

/// Deformation gradient of the map from the triangle's local frame to flat positions x1..x3.
inline Eigen::Matrix2d deformation_gradient(const LocalTriangle& t, const Eigen::Vector2d& x1,
                                            const Eigen::Vector2d& x2, const Eigen::Vector2d& x3) {
  const Eigen::Vector2d e1 = x2 - x1, e2 = x3 - x1;
  Eigen::Matrix2d F;
  // F * (a, 0) = e1 and F * (b, c) = e2.
  F.col(0) = e1 / t.a;
  F.col(1) = (e2 - t.b * F.col(0)) / t.c;
  return F;
}

/// Singular values s1 >= |s2| of a 2x2 matrix, s2 carrying the sign of the determinant
/// (negative for a mirrored triangle).
inline std::pair<double, double> signed_singular_values(const Eigen::Matrix2d& F) {
  const double conformal = std::hypot(F(0, 0) + F(1, 1), F(1, 0) - F(0, 1)) * 0.5;
  const double anti = std::hypot(F(0, 0) - F(1, 1), F(1, 0) + F(0, 1)) * 0.5;
  return {conformal + anti, conformal - anti};
}

/// Unsigned angle at p between p->q and p->r.
template <class V>
double corner_angle(const V& p, const V& q, const V& r) {
  const V u = q - p, v = r - p;
  double s;
  if constexpr (V::RowsAtCompileTime == 2)
    s = std::abs(cross2(u, v));
  else
    s = u.cross(v).norm();
  return std::atan2(s, u.dot(v));
}

}  // namespace blankflat::flatten_detail
