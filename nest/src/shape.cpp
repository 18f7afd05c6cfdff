#include "nest/shape.hpp"

#include <cmath>

namespace blankflat {

double ring_area(const Ring& ring) {
  double twice = 0.0;
  for (size_t i = 0, n = ring.size(); i < n; ++i) {
    const Eigen::Vector2d& a = ring[i];
    const Eigen::Vector2d& b = ring[(i + 1) % n];
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * twice;
}

double shape_area(const Shape& shape) {
  double area = std::abs(ring_area(shape.outer));
  for (const Ring& hole : shape.holes) area -= std::abs(ring_area(hole));
  return area;
}

Box2 bounding_box(const Ring& ring) {
  Box2 box;
  if (ring.empty()) return box;
  box.lo = box.hi = ring.front();
  for (const Eigen::Vector2d& p : ring) {
    box.lo = box.lo.cwiseMin(p);
    box.hi = box.hi.cwiseMax(p);
  }
  return box;
}

Shape placed(const Shape& shape, double degrees, const Eigen::Vector2d& offset) {
  const auto move = [&](const Ring& ring) {
    Ring out;
    out.reserve(ring.size());
    for (const Eigen::Vector2d& p : ring) out.push_back(turned(p, degrees) + offset);
    return out;
  };
  Shape out{move(shape.outer), {}};
  for (const Ring& hole : shape.holes) out.holes.push_back(move(hole));
  return out;
}

}  // namespace blankflat
