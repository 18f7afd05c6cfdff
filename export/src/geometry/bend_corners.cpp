#include "export/bend_corners.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/error.hpp"

namespace blankflat {

namespace {

using Eigen::Vector2d;

// A bend's zone in the flat: the band of its developed width about its centre line.
struct Zone {
  Vector2d origin, along, across;
  double length = 0.0, half_width = 0.0;
  double offset(const Vector2d& p) const { return (p - origin).dot(across); }
  double position(const Vector2d& p) const { return (p - origin).dot(along); }
};

std::optional<Zone> zone_of(const BendLine& line) {
  const Vector2d d = line.end - line.start;
  if (!(d.norm() > 0.0) || !(line.width > 0.0)) return std::nullopt;
  Zone z;
  z.origin = line.start;
  z.along = d.normalized();
  z.across = Vector2d(-z.along.y(), z.along.x());
  z.length = d.norm();
  z.half_width = 0.5 * line.width;
  return z;
}

// The point where the lines through a, b and through c, d cross; none when parallel.
std::optional<Vector2d> crossing(const Vector2d& a, const Vector2d& b, const Vector2d& c,
                                 const Vector2d& d) {
  const Vector2d r = b - a, s = d - c;
  const double denominator = r.x() * s.y() - r.y() * s.x();
  if (std::abs(denominator) <= 1e-9 * r.norm() * s.norm()) return std::nullopt;
  const Vector2d q = c - a;
  return a + r * ((q.x() * s.y() - q.y() * s.x()) / denominator);
}

// Moves the end of `line` nearer to `near` onto segment p-q, where the centre line crosses it.
void extend_to(BendLine& line, const Vector2d& near, const Vector2d& p, const Vector2d& q) {
  const auto hit = crossing(line.start, line.end, p, q);
  if (!hit) return;
  const double t = (*hit - p).dot(q - p) / (q - p).squaredNorm();
  if (t < -1e-6 || t > 1.0 + 1e-6) return;
  ((line.start - near).norm() < (line.end - near).norm() ? line.start : line.end) = *hit;
}

struct Corner {
  int a = -1, b = -1;  // outline vertices on the two flange ends, where the zones begin
  Vector2d meet;       // where the flange ends' lines meet
};

// The closed corner whose tip is outline vertex t, between zones `first` (walked backwards from
// t) and `second` (forwards), if the outline there has that shape.
std::optional<Corner> corner_at(const Contour& outline, int t, const Zone& first,
                                const Zone& second, double tol) {
  const int n = static_cast<int>(outline.points.size());
  const auto at = [&](int i) -> const Vector2d& { return outline.points[((i % n) + n) % n]; };
  const auto bulge = [&](int i) { return outline.bulges[static_cast<size_t>(((i % n) + n) % n)]; };
  const Vector2d& tip = at(t);
  // The tip lies on a long side of each zone.
  if (std::abs(std::abs(first.offset(tip)) - first.half_width) > tol ||
      std::abs(std::abs(second.offset(tip)) - second.half_width) > tol)
    return std::nullopt;
  const double reach = 2.0 * (first.half_width + second.half_width) + tol;
  const auto inside = [&](const Zone& z, const Vector2d& p) {
    const double s = z.position(p);
    return std::abs(z.offset(p)) <= z.half_width + tol && s >= -reach && s <= z.length + reach;
  };
  // Walks from the tip while the outline stays in the zone; the last vertex in it must lie on
  // the zone's other long side, reached by a straight flange end from outside.
  const auto walk = [&](const Zone& z, int step) -> std::optional<int> {
    int i = t;
    for (int k = 1; k < n / 2; ++k) {
      if (!inside(z, at(t + step * k))) {
        if (std::abs(z.offset(at(i)) + z.offset(tip)) > tol) return std::nullopt;
        if (i == t || bulge(step > 0 ? i : i - 1) != 0.0) return std::nullopt;
        return i;
      }
      i = t + step * k;
    }
    return std::nullopt;
  };
  const auto a = walk(first, -1), b = walk(second, +1);
  if (!a || !b) return std::nullopt;
  const auto meet = crossing(at(*a - 1), at(*a), at(*b), at(*b + 1));
  if (!meet || std::abs(first.offset(*meet)) > first.half_width + tol ||
      std::abs(second.offset(*meet)) > second.half_width + tol)
    return std::nullopt;
  return Corner{((*a % n) + n) % n, ((*b % n) + n) % n, *meet};
}

// The outline with the vertices from corner.a to corner.b replaced by corner.meet.
Contour closed(const Contour& outline, const Corner& corner) {
  const int n = static_cast<int>(outline.points.size());
  Contour out = outline;
  out.points.clear();
  out.bulges.clear();
  for (int k = 0; k < n; ++k) {
    const int i = (corner.b + k) % n;  // from the flange end after the corner round to it
    const bool removed = ((i - corner.a + n) % n) <= ((corner.b - corner.a + n) % n);
    if (i == corner.b) {
      out.points.push_back(corner.meet);
      out.bulges.push_back(0.0);
    } else if (!removed) {
      out.points.push_back(outline.points[static_cast<size_t>(i)]);
      out.bulges.push_back(outline.bulges[static_cast<size_t>(i)]);
    }
  }
  return out;
}

}  // namespace

void close_bend_corners(Blank& blank, double tolerance) {
  const double tol = std::max(2.0 * tolerance, 1e-3);
  for (size_t i = 0; i < blank.bend_lines.size(); ++i) {
    for (size_t j = 0; j < blank.bend_lines.size(); ++j) {
      const auto first = zone_of(blank.bend_lines[i]), second = zone_of(blank.bend_lines[j]);
      if (i == j || !first || !second) continue;
      if (std::abs(first->along.x() * second->along.y() - first->along.y() * second->along.x()) <
          std::sin(M_PI / 36.0))
        continue;  // nearly parallel bends make no corner
      for (int t = 0; t < static_cast<int>(blank.outer.points.size()); ++t) {
        const auto corner = corner_at(blank.outer, t, *first, *second, tol);
        if (!corner) continue;
        Blank trial = blank;
        trial.outer = closed(blank.outer, *corner);
        // Only a slit is filled: a corner whose outline already is the extended flange ends (a
        // square relief) stays as it is.
        const double filled = signed_area(trial.outer) - signed_area(blank.outer);
        if (!(filled > tol * (first->half_width + second->half_width))) continue;
        const Vector2d a = blank.outer.points[static_cast<size_t>(corner->a)];
        const Vector2d b = blank.outer.points[static_cast<size_t>(corner->b)];
        const Vector2d tip = blank.outer.points[static_cast<size_t>(t)];
        extend_to(trial.bend_lines[i], tip, a, corner->meet);
        extend_to(trial.bend_lines[j], tip, corner->meet, b);
        try {
          check_blank(trial, tolerance, "blank");
        } catch (const Error&) {
          continue;
        }
        ++trial.closed_corners;
        blank = std::move(trial);
        t = -1;  // the outline changed: look again from its start
      }
    }
  }
}

}  // namespace blankflat
