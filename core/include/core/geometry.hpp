#pragma once
// Small geometric primitives shared by every stage: the 2-D cross product, turns in degrees,
// triangle thinness, and the tolerances that decide when a triangle or a pair of points is
// degenerate.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace blankflat {

/// Points closer than this (mm) are one point, and a triangle with a height below it has no
/// area: the corners an STL file repeats with rounding, far below any sheet's thickness.
inline constexpr double kWeldTolerance = 1e-4;

/// A triangle whose smallest height is below this fraction of its longest edge has no usable
/// angles (its smallest one rounds to zero): the element kernels and the face refinement skip
/// or refuse it. Relative, so it does not depend on units.
inline constexpr double kThinTriangle = 1e-10;

/// Sheet preparation drops triangles thinner than this fraction (zero-area caps and needles,
/// coincident corners) before it cuts seams: coarser than kThinTriangle, because a seam through
/// a needle would leave a sliver no flattening can hold.
inline constexpr double kDroppedSliver = 1e-8;

/// The z of the 3-D cross product of two plane vectors: twice the signed area they span,
/// positive when v is counter-clockwise of u.
inline double cross2(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return u.x() * v.y() - u.y() * v.x();
}

/// Twice the signed area of the plane triangle (a, b, c): positive when it runs
/// counter-clockwise.
inline double orient2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                       const Eigen::Vector2d& c) {
  return cross2(b - a, c - a);
}

/// The unit vector at `angle_deg` counter-clockwise from +x, exact at multiples of 90 degrees
/// (sin and cos of a rounded pi / 2 are not), so that points turned by a quarter turn, or the
/// ends of an arc at 0, 90, 180 or 270 degrees, land on the same numbers as lines drawn there.
inline Eigen::Vector2d unit_deg(double angle_deg) {
  double turn = std::fmod(angle_deg, 360.0);
  if (turn < 0.0) turn += 360.0;
  if (turn == 0.0) return {1.0, 0.0};
  if (turn == 90.0) return {0.0, 1.0};
  if (turn == 180.0) return {-1.0, 0.0};
  if (turn == 270.0) return {0.0, -1.0};
  // pi / 180 spelt out: this header is also built as C++17 (the libnest2d benchmark).
  const double radians = turn * (3.14159265358979323846 / 180.0);
  return {std::cos(radians), std::sin(radians)};
}

/// p turned about the origin by the unit vector `unit` (its cosine and sine): by one of
/// unit_deg's quarter turns it only swaps and negates coordinates.
inline Eigen::Vector2d turned(const Eigen::Vector2d& p, const Eigen::Vector2d& unit) {
  return {unit.x() * p.x() - unit.y() * p.y(), unit.y() * p.x() + unit.x() * p.y()};
}

/// p turned by `degrees` counter-clockwise about the origin (unit_deg's turn: a multiple of 90
/// degrees exactly). The one turn nests and drawings are both moved by, so a placed part and
/// its moved drawing land on the same numbers.
inline Eigen::Vector2d turned(const Eigen::Vector2d& p, double degrees) {
  return turned(p, unit_deg(degrees));
}

/// The distance from p to the segment from a to b (to a when the segment has no length).
inline double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                  const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

/// True when a triangle of twice the area `twice_area` and longest edge `longest` is thinner
/// than `relative` (its smallest height below relative x longest), or any figure is NaN.
inline bool is_thin(double twice_area, double longest, double relative) {
  return !(twice_area > relative * longest * longest);
}

}  // namespace blankflat
