#pragma once
// A part's outline with its holes in the plane, as the nester takes it, and the placement that
// moves it: a turn about its own origin, then a shift.

#include <Eigen/Core>
#include <vector>

#include "core/geometry.hpp"  // turned, the turn placements make

namespace blankflat {

/// A closed ring of points, the first not repeated at the end.
using Ring = std::vector<Eigen::Vector2d>;

struct Shape {
  Ring outer;
  std::vector<Ring> holes;
};

struct Box2 {
  Eigen::Vector2d lo = Eigen::Vector2d::Zero(), hi = Eigen::Vector2d::Zero();
};

/// The ring's signed area: positive counter-clockwise.
double ring_area(const Ring& ring);

/// The area inside the outer ring and outside the holes, whatever their orientations.
double shape_area(const Shape& shape);

/// The smallest box holding the ring's points.
Box2 bounding_box(const Ring& ring);

/// `shape` turned by `degrees` about its own origin, then moved by `offset`: where a
/// placement puts it. Each point is turned(p, degrees) (core/geometry.hpp) + offset, in that
/// order.
Shape placed(const Shape& shape, double degrees, const Eigen::Vector2d& offset);

}  // namespace blankflat
