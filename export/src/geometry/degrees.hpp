#pragma once
// Directions given in degrees, as DXF gives its angles.

#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace blankflat {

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
  const double radians = turn * (std::numbers::pi / 180.0);
  return {std::cos(radians), std::sin(radians)};
}

}  // namespace blankflat
