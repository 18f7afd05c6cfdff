#pragma once
// Fitting lines, arcs and circles to boundary polylines within a chordal tolerance.

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <vector>

namespace blankflat {

struct FitOptions {
  double tolerance = 0.01;  ///< largest distance (mm) of any input point from the fitted curve
  bool arcs = true;         ///< false: lines only
  /// Also hold the midpoints of the input segments to the tolerance. Right when the polyline
  /// itself is the true shape (a mesh file); wrong when its vertices are samples of a CAD curve
  /// and its chords cut inside it (a tessellated CAD edge), where only the vertices count.
  bool check_midpoints = false;
  double max_sweep = std::numbers::pi;  ///< longest arc, radians; CAM is happiest with <= 180 deg
};

/// Lines and arcs replacing an open polyline. Segment s runs from points[breaks[s]] to
/// points[breaks[s + 1]] with bulge bulges[s] (DXF convention, 0 = line).
struct FittedRun {
  std::vector<int> breaks;     ///< indices into the input, first 0 and last size() - 1
  std::vector<double> bulges;  ///< breaks.size() - 1 entries
};

/// Greedily replaces `points` (at least two, first and last kept exactly) by the longest lines
/// and arcs that stay within the tolerance; a line is preferred where both fit. Arcs pass
/// through their two end points and are least-squares fitted to the points between. No arc
/// has a sagitta (its distance from its chord) within the tolerance: such an arc is its chord
/// to within the tolerance, CAM controllers may refuse it, and shorter lines are used instead.
FittedRun fit_lines_and_arcs(const std::vector<Eigen::Vector2d>& points,
                             const FitOptions& options = {});

/// Largest distance of the interior points of `points` from the straight chord between its
/// first and last point (mm).
double deviation_from_chord(const std::vector<Eigen::Vector2d>& points);

struct CircleFit {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
  double max_deviation = INFINITY;  ///< largest | |p - centre| - radius | over the points, mm
};

/// Least-squares circle through `points` (algebraic start, then geometric Gauss-Newton).
/// With `check_midpoints` the deviation also covers the midpoints of the closed polygon's edges.
/// Returns max_deviation = infinity when the points are fewer than three or collinear.
CircleFit fit_circle(const std::vector<Eigen::Vector2d>& points, bool check_midpoints = false);

}  // namespace blankflat
