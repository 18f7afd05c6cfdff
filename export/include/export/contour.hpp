#pragma once
// Plane curves of a blank: closed contours and open feature lines made of line segments and
// circular arcs (DXF bulges), and exact measures over them.

#include <Eigen/Core>
#include <utility>
#include <vector>

namespace blankflat {

/// A chain of line segments and circular arcs in the flat plane (mm).
///
/// Segment i runs from points[i] to points[i + 1] (for a closed contour the last segment runs
/// back to points[0]; the first point is not repeated). Its shape is bulges[i], the DXF bulge
/// tan(sweep / 4): 0 is a straight line, > 0 an arc turning counter-clockwise, < 0 clockwise,
/// +-1 a half circle. A full circle (is_circle) is also stored as its two half arcs, so code that
/// walks segments needs no special case; writers that know circles use centre and radius.
struct Contour {
  std::vector<Eigen::Vector2d> points;
  std::vector<double> bulges;  ///< points.size() entries when closed, points.size() - 1 when open
  bool closed = true;
  bool is_circle = false;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< circles only
  double radius = 0.0;                               ///< circles only

  int segment_count() const { return static_cast<int>(bulges.size()); }
  const Eigen::Vector2d& start(int segment) const { return points[segment]; }
  const Eigen::Vector2d& end(int segment) const {
    return points[(segment + 1) % static_cast<int>(points.size())];
  }
};

/// A circle of `radius` around `centre` as a closed contour, counter-clockwise or clockwise.
Contour circle_contour(const Eigen::Vector2d& centre, double radius, bool counter_clockwise);

/// Signed enclosed area (mm^2), exact for arcs: > 0 for counter-clockwise contours.
/// 0 for open contours.
double signed_area(const Contour& contour);

/// Length along the contour (mm), exact for arcs.
double length(const Contour& contour);

/// Axis-aligned bounding box, exact for arcs: (min, max).
std::pair<Eigen::Vector2d, Eigen::Vector2d> bounding_box(const Contour& contour);

/// Points along the contour, arcs split so that no chord is farther than `chord_tolerance`
/// (mm) from its arc. Closed contours do not repeat the first point.
std::vector<Eigen::Vector2d> tessellate(const Contour& contour, double chord_tolerance);

/// True when `p` lies inside the closed polygon `polygon` (even-odd rule; either orientation).
bool inside(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& polygon);

/// Centre, radius and signed sweep angle (radians) of the arc from a to b with `bulge` != 0.
struct Arc {
  Eigen::Vector2d centre;
  double radius;
  double sweep;
};
Arc arc_from_bulge(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double bulge);

}  // namespace blankflat
