#include "export/orient.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/geometry.hpp"
#include "core/trimesh.hpp"
#include "flat_pattern_check.hpp"
#include "mesh/topology.hpp"

namespace blankflat {

using Eigen::Vector2d;
using UV = VertexUV;

namespace {

// How the triangle's 3D tangent plane maps onto the flat plane, applied to `d`.
Vector2d map_direction(const TriMesh& mesh, const UV& uv, int t, const Eigen::Vector3d& d) {
  const auto f = mesh.F.row(t);
  Eigen::Matrix<double, 3, 2> g;
  g.col(0) = (mesh.V.row(f(1)) - mesh.V.row(f(0))).transpose();
  g.col(1) = (mesh.V.row(f(2)) - mesh.V.row(f(0))).transpose();
  Eigen::Matrix2d h;
  h.col(0) = (uv.row(f(1)) - uv.row(f(0))).transpose();
  h.col(1) = (uv.row(f(2)) - uv.row(f(0))).transpose();
  const Eigen::Matrix2d gram = g.transpose() * g;
  if (!(std::abs(gram.determinant()) > 0.0)) return Vector2d::Zero();
  return h * gram.inverse() * (g.transpose() * d);
}

// True when the area centroid of the sheet's triangles lies ahead of its bounding box's centre
// along `axis`, or on it and to the left of the axis: turning the sheet half a turn then puts the
// centroid behind (or below). The minimum rectangle gives its long side's direction up to its
// sense, and the solver's rotation would decide that from the mesh; this decides it from the flat
// shape alone, so a finer or coarser mesh of one part gives one drawing.
bool centroid_ahead(const TriMesh& mesh, const UV& uv, const std::vector<int>& triangles,
                    const std::vector<int>& vertices, const Vector2d& axis) {
  const Vector2d across(-axis.y(), axis.x());
  Vector2d lo = Vector2d::Constant(INFINITY), hi = Vector2d::Constant(-INFINITY);
  for (int v : vertices) {
    const Vector2d q(axis.dot(uv.row(v)), across.dot(uv.row(v)));
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  Vector2d moment = Vector2d::Zero();
  double area = 0.0;
  for (int t : triangles) {
    if (is_filler(mesh, t)) continue;
    const auto f = mesh.F.row(t);
    const double a =
        0.5 * std::abs(cross2(uv.row(f(1)) - uv.row(f(0)), uv.row(f(2)) - uv.row(f(0))));
    const Vector2d middle = (uv.row(f(0)) + uv.row(f(1)) + uv.row(f(2))).transpose() / 3.0;
    moment += a * Vector2d(axis.dot(middle), across.dot(middle));
    area += a;
  }
  if (!(area > 0.0)) return false;
  const Vector2d offset = moment / area - 0.5 * (lo + hi);
  // Solver noise is some 1e-9 of the size; a shape that is the same both ways is either.
  const double tie = 1e-6 * (hi - lo).norm();
  if (std::abs(offset.x()) > tie) return offset.x() > 0.0;
  return offset.y() > tie;
}

}  // namespace

std::vector<Vector2d> convex_hull(std::vector<Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const Vector2d& a, const Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  // Andrew's monotone chain: lower hull left to right, then upper hull right to left.
  std::vector<Vector2d> hull(2 * points.size());
  size_t k = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && cross2(hull[k - 1] - hull[k - 2], points[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  for (size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross2(hull[k - 1] - hull[k - 2], points[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

MinRectangle min_area_rectangle(const std::vector<Vector2d>& points) {
  const std::vector<Vector2d> h = convex_hull(points);
  const int m = static_cast<int>(h.size());
  MinRectangle best;
  if (m < 2) return best;
  if (m == 2) {
    best.width = (h[1] - h[0]).norm();
    best.axis = (h[1] - h[0]) / best.width;
    return best;
  }
  auto next = [m](int k) { return (k + 1) % m; };
  double best_area = INFINITY;
  int right = 0, far = 0, left = 0;
  for (int i = 0; i < m; ++i) {
    const Vector2d u = (h[next(i)] - h[i]).normalized();
    const Vector2d v(-u.y(), u.x());  // into the hull: it is counter-clockwise
    if (i == 0) {
      for (int k = 0; k < m; ++k) {
        if (h[k].dot(u) > h[right].dot(u)) right = k;
        if (h[k].dot(v) > h[far].dot(v)) far = k;
        if (h[k].dot(u) < h[left].dot(u)) left = k;
      }
    } else {
      // Rotating calipers: each extreme point only ever moves forward around the hull.
      for (int s = 0; s < m && (h[next(right)] - h[right]).dot(u) > 0.0; ++s) right = next(right);
      for (int s = 0; s < m && (h[next(far)] - h[far]).dot(v) > 0.0; ++s) far = next(far);
      for (int s = 0; s < m && (h[next(left)] - h[left]).dot(u) < 0.0; ++s) left = next(left);
    }
    const double along = (h[right] - h[left]).dot(u);
    const double across = (h[far] - h[i]).dot(v);
    if (along * across < best_area * (1.0 - 1e-12)) {
      best_area = along * across;
      best.width = std::max(along, across);
      best.height = std::min(along, across);
      best.axis = along >= across ? u : v;
    }
  }
  return best;
}

UV orient_blanks(const TriMesh& mesh, const UV& uv, const OrientOptions& options) {
  export_detail::check_flat_pattern(mesh, uv, "place");
  if (!(options.gap >= 0.0)) {
    throw Error(fmt::format("the gap between blanks must be zero or more (got {} mm)", options.gap),
                ErrorCode::bad_option);
  }
  if (options.orientation == Orientation::direction && !(options.direction.norm() > 0.0)) {
    throw Error("the direction to align with X is zero; give a 3D direction such as 1,0,0",
                ErrorCode::bad_option);
  }
  int count = 0;
  const Eigen::VectorXi comp = triangle_components(mesh, &count);
  std::vector<std::vector<int>> vertices(static_cast<size_t>(count));
  std::vector<std::vector<int>> triangles(static_cast<size_t>(count));
  {
    std::vector<int> owner(static_cast<size_t>(mesh.vertex_count()), -1);
    for (int t = 0; t < mesh.triangle_count(); ++t) {
      triangles[comp(t)].push_back(t);
      for (int k = 0; k < 3; ++k) {
        int& o = owner[mesh.F(t, k)];
        if (o < 0) {
          o = comp(t);
          vertices[comp(t)].push_back(mesh.F(t, k));
        }
      }
    }
  }

  UV out = uv;
  for (int c = 0; c < count; ++c) {
    double area = 0.0;
    for (int t : triangles[c]) {
      if (is_filler(mesh, t)) continue;
      const auto f = mesh.F.row(t);
      area += cross2(out.row(f(1)) - out.row(f(0)), out.row(f(2)) - out.row(f(0)));
    }
    if (area < 0.0) {
      for (int v : vertices[c]) out(v, 0) = -out(v, 0);
    }

    Vector2d axis = Vector2d::UnitX();  // the flat direction that is to become +X
    if (options.orientation == Orientation::min_rectangle) {
      std::vector<Vector2d> points;
      for (int v : vertices[c]) points.push_back(out.row(v).transpose());
      axis = min_area_rectangle(points).axis;
      if (centroid_ahead(mesh, out, triangles[c], vertices[c], axis)) axis = -axis;
    } else if (options.orientation == Orientation::direction) {
      const Eigen::Vector3d d = options.direction.normalized();
      Vector2d sum = Vector2d::Zero();
      double total = 0.0;
      for (int t : triangles[c]) {
        if (is_filler(mesh, t)) continue;
        const auto f = mesh.F.row(t);
        const double a =
            0.5 *
            (mesh.V.row(f(1)) - mesh.V.row(f(0))).cross(mesh.V.row(f(2)) - mesh.V.row(f(0))).norm();
        sum += a * map_direction(mesh, out, t, d);
        total += a;
      }
      if (!(sum.norm() > 1e-3 * total)) {
        throw Error(
            fmt::format("the direction ({}, {}, {}) is normal to blank {} (or cancels out over "
                        "it), so it cannot be aligned with X; give a direction along the sheet",
                        d.x(), d.y(), d.z(), c),
            ErrorCode::bad_option);
      }
      axis = sum.normalized();
    }
    const Eigen::Matrix2d rotation =
        (Eigen::Matrix2d() << axis.x(), axis.y(), -axis.y(), axis.x()).finished();
    for (int v : vertices[c]) out.row(v) = (rotation * out.row(v).transpose()).transpose();
  }

  if (options.orientation == Orientation::keep && count == 1) return out;
  double cursor = 0.0;
  for (int c = 0; c < count; ++c) {
    Vector2d lo = Vector2d::Constant(INFINITY);
    Vector2d hi = Vector2d::Constant(-INFINITY);
    for (int v : vertices[c]) {
      lo = lo.cwiseMin(out.row(v).transpose());
      hi = hi.cwiseMax(out.row(v).transpose());
    }
    const Vector2d shift(cursor - lo.x(), -lo.y());
    for (int v : vertices[c]) out.row(v) += shift.transpose();
    cursor += hi.x() - lo.x() + options.gap;
  }
  return out;
}

}  // namespace blankflat
