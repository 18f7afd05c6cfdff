#include "export/contour.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/geometry.hpp"

namespace blankflat {

using Eigen::Vector2d;

namespace {}  // namespace

Contour circle_contour(const Vector2d& centre, double radius, bool counter_clockwise) {
  Contour c;
  c.points = {centre + Vector2d(radius, 0.0), centre - Vector2d(radius, 0.0)};
  const double b = counter_clockwise ? 1.0 : -1.0;
  c.bulges = {b, b};
  c.is_circle = true;
  c.centre = centre;
  c.radius = radius;
  return c;
}

Arc arc_from_bulge(const Vector2d& a, const Vector2d& b, double bulge) {
  const Vector2d chord = b - a;
  const double len = chord.norm();
  const Vector2d left(-chord.y(), chord.x());  // |left| = len
  // Centre = chord midpoint + left unit normal * (len/2) / tan(sweep/2), with
  // tan(sweep/2) = 2 bulge / (1 - bulge^2).
  Arc arc;
  arc.centre = 0.5 * (a + b) + left * ((1.0 - bulge * bulge) / (4.0 * bulge));
  arc.radius = len * (1.0 + bulge * bulge) / (4.0 * std::abs(bulge));
  arc.sweep = 4.0 * std::atan(bulge);
  return arc;
}

double signed_area(const Contour& contour) {
  if (!contour.closed) return 0.0;
  double twice = 0.0;
  double segments = 0.0;
  for (int i = 0; i < contour.segment_count(); ++i) {
    const Vector2d& a = contour.start(i);
    const Vector2d& b = contour.end(i);
    twice += cross2(a, b);
    if (contour.bulges[i] != 0.0) {
      // The circular segment between chord and arc; positive bulges add area on the right.
      const Arc arc = arc_from_bulge(a, b, contour.bulges[i]);
      segments += 0.5 * arc.radius * arc.radius * (arc.sweep - std::sin(arc.sweep));
    }
  }
  return 0.5 * twice + segments;
}

double length(const Contour& contour) {
  double total = 0.0;
  for (int i = 0; i < contour.segment_count(); ++i) {
    const Vector2d& a = contour.start(i);
    const Vector2d& b = contour.end(i);
    if (contour.bulges[i] == 0.0) {
      total += (b - a).norm();
    } else {
      const Arc arc = arc_from_bulge(a, b, contour.bulges[i]);
      total += arc.radius * std::abs(arc.sweep);
    }
  }
  return total;
}

std::pair<Vector2d, Vector2d> bounding_box(const Contour& contour) {
  Vector2d lo = Vector2d::Constant(INFINITY);
  Vector2d hi = Vector2d::Constant(-INFINITY);
  auto add = [&](const Vector2d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const Vector2d& p : contour.points) add(p);
  for (int i = 0; i < contour.segment_count(); ++i) {
    if (contour.bulges[i] == 0.0) continue;
    const Arc arc = arc_from_bulge(contour.start(i), contour.end(i), contour.bulges[i]);
    const Vector2d from = contour.start(i) - arc.centre;
    const double start = std::atan2(from.y(), from.x());
    // The arc reaches an axis extreme when one of the four quadrant angles lies in its sweep.
    for (int k = 0; k < 4; ++k) {
      const double angle = k * std::numbers::pi / 2.0;
      double offset = arc.sweep > 0.0 ? angle - start : start - angle;
      offset = std::fmod(offset, 2.0 * std::numbers::pi);
      if (offset < 0.0) offset += 2.0 * std::numbers::pi;
      if (offset < std::abs(arc.sweep)) {
        add(arc.centre + arc.radius * Vector2d(std::cos(angle), std::sin(angle)));
      }
    }
  }
  return {lo, hi};
}

std::vector<Vector2d> tessellate(const Contour& contour, double chord_tolerance) {
  std::vector<Vector2d> out;
  for (int i = 0; i < contour.segment_count(); ++i) {
    const Vector2d& a = contour.start(i);
    out.push_back(a);
    if (contour.bulges[i] == 0.0) continue;
    const Arc arc = arc_from_bulge(a, contour.end(i), contour.bulges[i]);
    // A chord spanning angle d lies r (1 - cos(d/2)) inside its arc.
    const double ratio = std::clamp(1.0 - chord_tolerance / arc.radius, 0.0, 1.0);
    // At least a thousandth of a radian: a radius that dwarfs the tolerance (ratio 1) needs no
    // finer steps, and a zero step would make the step count infinite.
    const double max_step = std::clamp(2.0 * std::acos(ratio), 1e-3, std::numbers::pi / 4.0);
    const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(arc.sweep) / max_step)));
    const Vector2d from = a - arc.centre;
    for (int k = 1; k < steps; ++k) {
      const double t = arc.sweep * k / steps;
      out.push_back(arc.centre + Eigen::Rotation2Dd(t) * from);
    }
  }
  if (!contour.closed && !contour.points.empty()) out.push_back(contour.points.back());
  return out;
}

bool inside(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& polygon) {
  bool in = false;
  const size_t n = polygon.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

}  // namespace blankflat
