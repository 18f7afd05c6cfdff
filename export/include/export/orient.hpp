#pragma once
// Placing the flat pattern on the sheet: rotation per blank and a row layout of several blanks.

#include <Eigen/Core>
#include <vector>

#include "core/trimesh.hpp"

namespace blankflat {

enum class Orientation {
  /// The minimum-area bounding rectangle axis-aligned, its long side on X, in the sense that
  /// puts the blank's area centroid left of the rectangle's centre (on it: below), so the
  /// drawing depends on the flat shape only, not on the mesh or the solver.
  min_rectangle,
  keep,       ///< the solver's rotation (a single blank is not moved at all)
  direction,  ///< a given 3D direction (rolling direction) along +X
};

struct OrientOptions {
  Orientation orientation = Orientation::min_rectangle;
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  ///< for Orientation::direction
  double gap = 10.0;  ///< mm between the bounding boxes of neighbouring blanks in the row
};

/// Rigidly moves each connected sheet of `uv` (#V x 2, mm; filler triangles move with their
/// sheet): a sheet whose triangles run clockwise is first mirrored so its front faces up, then
/// rotated as `options` asks. Unless orientation is `keep` with a single sheet, the sheets are
/// then laid out left to right in component order with their bounding boxes' lower edges on
/// y = 0, the first starting at x = 0, `gap` apart. Vertices used by no triangle stay put.
/// Throws Error when uv does not match the mesh or is not finite, when gap is negative, or
/// when `direction` is zero or (nearly) normal to a whole sheet.
Eigen::Matrix<double, Eigen::Dynamic, 2> orient_blanks(
    const TriMesh& mesh, const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv,
    const OrientOptions& options = {});

/// Convex hull of `points`, counter-clockwise, without collinear points.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> points);

/// The minimum-area rectangle enclosing `points` (rotating calipers over the hull's edges).
struct MinRectangle {
  double width = 0.0;                               ///< extent along `axis`, mm; >= height
  double height = 0.0;                              ///< extent across it, mm
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();  ///< unit direction of the long side
};
MinRectangle min_area_rectangle(const std::vector<Eigen::Vector2d>& points);

}  // namespace blankflat
