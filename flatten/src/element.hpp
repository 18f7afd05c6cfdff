#pragma once
// Geometry of one constant-strain triangle, shared by the flattening and its figures.
// Internal to flatten/: not part of the library's interface.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "core/geometry.hpp"
#include "core/trimesh.hpp"

namespace blankflat::detail {

/// A 3D triangle in its own plane: p1 = (0, 0), p2 = (a, 0), p3 = (b, c) with c >= 0
/// (the paper's edge-aligned local frame, Fig. 1).
struct LocalTriangle {
  double a = 0.0, b = 0.0, c = 0.0;
  double area() const { return 0.5 * a * c; }
  /// True when the triangle is too thin to have usable angles (kThinTriangle), or it is NaN:
  /// that catches needles (one tiny edge) as well as caps (a corner on the opposite edge).
  bool too_thin() const {
    return is_thin(a * c, std::max({a, std::hypot(b, c), std::hypot(a - b, c)}), kThinTriangle);
  }
  /// Gradients of the linear shape functions N1, N2, N3 (the columns of the paper's B, eq. 11).
  Eigen::Matrix<double, 2, 3> gradients() const {
    Eigen::Matrix<double, 2, 3> g;
    g << -1.0 / a, 1.0 / a, 0.0, (b - a) / (a * c), -b / (a * c), 1.0 / c;
    return g;
  }
};

inline LocalTriangle local_triangle(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                                    const Eigen::Vector3d& p3) {
  LocalTriangle t;
  const Eigen::Vector3d e1 = p2 - p1, e2 = p3 - p1;
  t.a = e1.norm();
  if (!(t.a > 0)) return t;
  const Eigen::Vector3d ex = e1 / t.a;
  t.b = e2.dot(ex);
  t.c = (e2 - t.b * ex).norm();
  return t;
}

/// Every triangle's rest shape in the paper's local frame: from the chart of its face tag
/// (mesh.charts) where there is one, else its 3D triangle.
std::vector<LocalTriangle> rest_triangles(const TriMesh& mesh);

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

}  // namespace blankflat::detail
