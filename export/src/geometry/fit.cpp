#include "export/fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/geometry.hpp"
#include "core/trimesh.hpp"

namespace blankflat {

using Eigen::Vector2d;

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Angle (radians, in [0, 2 pi)) from u to v, measured counter-clockwise.
double ccw_angle(const Vector2d& u, const Vector2d& v) {
  double a = std::atan2(cross2(u, v), u.dot(v));
  return a < 0.0 ? a + kTwoPi : a;
}

// How a stretch of points is held within the tolerance: by a line or an arc of `bulge`, by
// nothing, or only by an arc too flat to write (a longer stretch may bend enough).
struct Fit {
  enum Kind { none, flat, curve } kind = none;
  double bulge = 0.0;
};

class RunFitter {
 public:
  RunFitter(const std::vector<Vector2d>& p, const FitOptions& o) : p_(p), o_(o) {}

  // A line or arc from p[i] to p[j] that holds every point between within the tolerance.
  Fit fit(int i, int j) const {
    if (fits_line(i, j)) return {Fit::curve, 0.0};
    if (o_.arcs && j - i >= 2) return fit_arc(i, j);
    return {};
  }

 private:
  bool fits_line(int i, int j) const {
    // Distance to a segment is convex, so the input chords' midpoints need no separate test.
    for (int k = i + 1; k < j; ++k) {
      if (distance_to_segment(p_[k], p_[i], p_[j]) > o_.tolerance) return false;
    }
    return true;
  }

  Fit fit_arc(int i, int j) const {
    const Vector2d& a = p_[i];
    const Vector2d& b = p_[j];
    const Vector2d mid = 0.5 * (a + b);
    const double half = 0.5 * (b - a).norm();
    if (half <= 0.0) return {};
    const Vector2d normal = Vector2d(a.y() - b.y(), b.x() - a.x()) / (2.0 * half);

    // Start from the circle through a, the middle point and b; its centre lies on the chord's
    // bisector at signed offset t.
    const Vector2d& m = p_[(i + j) / 2];
    const double side = cross2(b - a, m - a);
    if (std::abs(side) <= 1e-15 * (b - a).squaredNorm()) return {};
    // Circumcentre on the bisector: |c - a| = |c - m| gives t linearly.
    const Vector2d am = m - a;
    const double denom = 2.0 * normal.dot(am);
    if (denom == 0.0) return {};
    double t = (am.squaredNorm() - 2.0 * (mid - a).dot(am)) / denom;

    // Distance of q from the circle, |q - c| - r, computed as (|q - c|^2 - r^2) / (|q - c| + r)
    // with the squares' difference expanded: a nearly straight arc has a huge t, and |q - c|
    // and r then agree in all their digits, so their plain difference would call every point
    // (even one far off the chord) on the circle. Also gives the derivative by t.
    struct OffCircle {
      double distance, derivative;
    };
    const auto off_circle = [&](const Vector2d& q, double at) {
      const Vector2d e = q - mid;
      const double dist = (e - at * normal).norm(), r = std::hypot(half, at);
      const double distance =
          (e.squaredNorm() - half * half - 2.0 * at * normal.dot(e)) / (dist + r);
      const double sum_by_t = (dist > 0.0 ? (at - normal.dot(e)) / dist : 0.0) + at / r;
      return OffCircle{distance, (-2.0 * normal.dot(e) - distance * sum_by_t) / (dist + r)};
    };

    // Gauss-Newton on t over all interior points: the arc keeps its end points exactly.
    for (int iter = 0; iter < 8; ++iter) {
      double jtj = 0.0;
      double jtr = 0.0;
      for (int k = i + 1; k < j; ++k) {
        const OffCircle off = off_circle(p_[k], t);
        jtj += off.derivative * off.derivative;
        jtr += off.derivative * off.distance;
      }
      if (jtj == 0.0) break;
      const double step = jtr / jtj;
      t -= step;
      if (std::abs(step) < 1e-12 * (half + std::abs(t))) break;
    }

    const Vector2d c = mid + t * normal;
    const double r = std::hypot(half, t);
    const bool ccw = side < 0.0;  // points to the right of the chord: the arc turns left
    const Vector2d u = a - c;
    double sweep = ccw_angle(u, b - c);
    if (!ccw) sweep = kTwoPi - sweep;
    if (sweep > o_.max_sweep + 1e-9 || sweep <= 0.0) return {};

    // Every point must be on the circle within tolerance and in order along the arc.
    const double slack = o_.tolerance / r;
    auto along = [&](const Vector2d& q) {
      double s = ccw_angle(u, q - c);
      if (!ccw) s = s == 0.0 ? 0.0 : kTwoPi - s;
      return s > kTwoPi - slack ? s - kTwoPi : s;  // just before the start
    };
    double previous = 0.0;
    for (int k = i + 1; k < j; ++k) {
      if (!(std::abs(off_circle(p_[k], t).distance) <= o_.tolerance)) return {};
      const double s = along(p_[k]);
      if (s < previous - slack || s > sweep + slack) return {};
      previous = std::max(previous, s);
    }
    if (o_.check_midpoints) {
      for (int k = i; k < j; ++k) {
        if (!(std::abs(off_circle(0.5 * (p_[k] + p_[k + 1]), t).distance) <= o_.tolerance))
          return {};
      }
    }
    // An arc whose sagitta is within the tolerance is its chord to within the tolerance, and
    // CAM controllers may refuse such flat arcs (metres of radius over a few mm): lines instead.
    const double bulge = std::tan(sweep / 4.0);
    if (half * bulge <= o_.tolerance) return {Fit::flat, 0.0};
    return {Fit::curve, ccw ? bulge : -bulge};
  }

  const std::vector<Vector2d>& p_;
  const FitOptions& o_;
};

}  // namespace

FittedRun fit_lines_and_arcs(const std::vector<Vector2d>& points, const FitOptions& options) {
  FittedRun run;
  const int last = static_cast<int>(points.size()) - 1;
  if (last < 1) return run;
  const RunFitter fitter(points, options);
  run.breaks.push_back(0);
  int i = 0;
  while (i < last) {
    // Exponential then binary search for the farthest end that still fits: O(n log n) fits
    // for one long arc instead of O(n^2). A stretch held only by a too-flat arc does not end
    // the search, or a fillet whose short stretches are that flat (with a little noise, too
    // wobbly for a line) would come out as short lines.
    int good = i + 1;  // one input segment is its own line
    double good_bulge = 0.0;
    int reach = good;  // farthest end held within the tolerance at all
    int bad = last + 1;
    const auto probe_at = [&](int probe) {
      const Fit f = fitter.fit(i, probe);
      if (f.kind == Fit::none) {
        bad = probe;
        return false;
      }
      reach = probe;
      if (f.kind == Fit::curve) {
        good = probe;
        good_bulge = f.bulge;
      }
      return true;
    };
    for (int step = 1;; step *= 2) {
      const int probe = std::min(reach + step, last);
      if (probe == reach || !probe_at(probe)) break;
    }
    while (bad - reach > 1) probe_at((reach + bad) / 2);
    // Where the farthest stretch held is a too-flat arc, the farthest written curve before it.
    for (int far = reach; far - good > 1;) {
      const int probe = (good + far) / 2;
      const Fit f = fitter.fit(i, probe);
      if (f.kind == Fit::curve) {
        good = probe;
        good_bulge = f.bulge;
      } else {
        far = probe;
      }
    }
    run.breaks.push_back(good);
    run.bulges.push_back(good_bulge);
    i = good;
  }
  return run;
}

double deviation_from_chord(const std::vector<Vector2d>& points) {
  double worst = 0.0;
  for (size_t k = 1; k + 1 < points.size(); ++k) {
    worst = std::max(worst, distance_to_segment(points[k], points.front(), points.back()));
  }
  return worst;
}

CircleFit fit_circle(const std::vector<Vector2d>& points, bool check_midpoints) {
  CircleFit fit;
  const int n = static_cast<int>(points.size());
  if (n < 3) return fit;
  // Algebraic start (x^2 + y^2 + D x + E y + F = 0), centred for conditioning.
  Vector2d mean = Vector2d::Zero();
  for (const Vector2d& p : points) mean += p;
  mean /= n;
  Eigen::MatrixXd A(n, 3);
  Eigen::VectorXd rhs(n);
  for (int k = 0; k < n; ++k) {
    const Vector2d q = points[k] - mean;
    A.row(k) << q.x(), q.y(), 1.0;
    rhs(k) = -q.squaredNorm();
  }
  const Eigen::Vector3d s = A.colPivHouseholderQr().solve(rhs);
  Vector2d c(-0.5 * s(0), -0.5 * s(1));
  double r2 = c.squaredNorm() - s(2);
  if (!(r2 > 0.0) || !all_finite(c)) return fit;
  double r = std::sqrt(r2);
  // Geometric refinement: minimise sum (|q - c| - r)^2 over (cx, cy, r).
  for (int iter = 0; iter < 20; ++iter) {
    Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
    Eigen::Vector3d jtr = Eigen::Vector3d::Zero();
    for (const Vector2d& p : points) {
      const Vector2d d = p - mean - c;
      const double dist = d.norm();
      if (dist == 0.0) continue;
      const Eigen::Vector3d jac(-d.x() / dist, -d.y() / dist, -1.0);
      jtj += jac * jac.transpose();
      jtr += jac * (dist - r);
    }
    const Eigen::Vector3d step = jtj.ldlt().solve(jtr);
    if (!all_finite(step)) break;
    c -= step.head<2>();
    r -= step(2);
    if (step.norm() < 1e-13 * r) break;
  }
  if (!(r > 0.0)) return fit;
  fit.centre = c + mean;
  fit.radius = r;
  fit.max_deviation = 0.0;
  for (int k = 0; k < n; ++k) {
    fit.max_deviation = std::max(fit.max_deviation, std::abs((points[k] - fit.centre).norm() - r));
    if (check_midpoints) {
      const Vector2d m = 0.5 * (points[k] + points[(k + 1) % n]);
      fit.max_deviation = std::max(fit.max_deviation, std::abs((m - fit.centre).norm() - r));
    }
  }
  return fit;
}

}  // namespace blankflat
