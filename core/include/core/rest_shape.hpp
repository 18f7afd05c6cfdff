#pragma once
// The rest shape of a mesh's triangles: the flat shape each would have unstrained.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/geometry.hpp"
#include "core/trimesh.hpp"

namespace blankflat {

/// The corners of every triangle in its rest shape: developed through the chart of its face tag
/// (a cylinder or cone into the plane z = 0, a stretch strip stretched in 3D), else its 3D
/// corners (no chart, or a chart of kind meshed). Corners of neighbouring triangles on one
/// chart agree, so angles and lengths may be compared across them.
std::vector<std::array<Eigen::Vector3d, 3>> rest_corners(const TriMesh& mesh);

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

/// The triangle p1 p2 p3 in its local frame; a = 0 (and b = c = 0) when p1 and p2 coincide.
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

/// Every triangle's rest shape (rest_corners) in its local frame.
std::vector<LocalTriangle> rest_triangles(const TriMesh& mesh);

}  // namespace blankflat
