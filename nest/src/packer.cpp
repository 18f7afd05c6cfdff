#include "packer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace blankflat::nest_detail {

namespace {

// Holes of a no-fit polygon narrower than this (twice the area over the perimeter) are
// rounding's, not the parts', in units.
constexpr double kThinnestHole = 16.0;

double perimeter(const Path& path) {
  double length = 0.0;
  for (size_t k = 0; k < path.size(); ++k) {
    const IntPoint &a = path[k], &b = path[(k + 1) % path.size()];
    length += std::hypot(static_cast<double>(b.X - a.X), static_cast<double>(b.Y - a.Y));
  }
  return length;
}

Path translated(const Path& path, const IntPoint& by) {
  Path out(path.size());
  for (size_t k = 0; k < path.size(); ++k) out[k] = IntPoint(path[k].X + by.X, path[k].Y + by.Y);
  return out;
}

// Exact predicates on whole units. Points are doubled, so that an edge's midpoint is whole
// too; products of differences below 2^31 fit in 128 bits with room.
struct Point2 {
  cInt x, y;
};

int orientation(const Point2& a, const Point2& b, const Point2& c) {
  const __int128 v = static_cast<__int128>(b.x - a.x) * (c.y - a.y) -
                     static_cast<__int128>(b.y - a.y) * (c.x - a.x);
  return (v > 0) - (v < 0);
}

// 1 strictly inside the polygon, 0 outside, -1 on its boundary.
int locate(const Point2& p, const std::vector<Point2>& polygon) {
  bool inside = false;
  for (size_t k = 0, n = polygon.size(); k < n; ++k) {
    const Point2& u = polygon[k];
    const Point2& v = polygon[(k + 1) % n];
    const int o = orientation(u, v, p);
    if (o == 0 && std::min(u.x, v.x) <= p.x && p.x <= std::max(u.x, v.x) &&
        std::min(u.y, v.y) <= p.y && p.y <= std::max(u.y, v.y))
      return -1;
    // An edge across p's horizontal, to p's right.
    if ((u.y > p.y) != (v.y > p.y) && (v.y > u.y ? o > 0 : o < 0)) inside = !inside;
  }
  return inside ? 1 : 0;
}

std::vector<Point2> doubled(const Path& path, const IntPoint& at) {
  std::vector<Point2> out;
  out.reserve(path.size());
  for (const IntPoint& q : path) out.push_back({2 * (q.X + at.X), 2 * (q.Y + at.Y)});
  return out;
}

// 1 strictly inside the form's material (inside its outer ring, outside its holes), 0
// outside, -1 on a ring.
int locate_in(const Point2& p, const std::vector<std::vector<Point2>>& rings) {
  const int in_outer = locate(p, rings.front());
  if (in_outer != 1) return in_outer;
  for (size_t h = 1; h < rings.size(); ++h) {
    const int in_hole = locate(p, rings[h]);
    if (in_hole != 0) return in_hole == 1 ? 0 : -1;
  }
  return 1;
}

std::vector<std::vector<Point2>> rings_of(const Form& f, const IntPoint& at) {
  std::vector<std::vector<Point2>> rings{doubled(f.outer, at)};
  for (const Path& hole : f.holes) rings.push_back(doubled(hole, at));
  return rings;
}

// Whether the materials of two forms, moved by `da` and `db`, meet: an edge of one properly
// crossing an edge of the other, or a corner or an edge's midpoint of one (on any of its rings:
// a point of its boundary has its material next to it) strictly inside the other's material.
// (Touching forms, and a form inside the other's hole, have none of these; overlapping ones
// have one, unless they are the same polygon in the same place, which the no-fit polygons never
// propose.)
bool interiors_overlap(const Form& a, const IntPoint& da, const Form& b, const IntPoint& db) {
  const auto p = rings_of(a, da), q = rings_of(b, db);
  for (const auto& u : p)
    for (const auto& v : q)
      for (size_t i = 0, n = u.size(); i < n; ++i) {
        const Point2 &a1 = u[i], &a2 = u[(i + 1) % n];
        for (size_t j = 0, m = v.size(); j < m; ++j) {
          const Point2 &b1 = v[j], &b2 = v[(j + 1) % m];
          if (orientation(a1, a2, b1) * orientation(a1, a2, b2) < 0 &&
              orientation(b1, b2, a1) * orientation(b1, b2, a2) < 0)
            return true;
        }
      }
  const auto any_inside = [](const std::vector<std::vector<Point2>>& u,
                             const std::vector<std::vector<Point2>>& v) {
    for (const auto& ring : u)
      for (size_t i = 0; i < ring.size(); ++i) {
        const Point2& c = ring[i];
        const Point2& d = ring[(i + 1) % ring.size()];
        if (locate_in(c, v) == 1 || locate_in({(c.x + d.x) / 2, (c.y + d.y) / 2}, v) == 1)
          return true;
      }
    return false;
  };
  return any_inside(p, q) || any_inside(q, p);
}

std::uint64_t key_of(int a, int ra, int b, int rb) {
  return (std::uint64_t(a) << 44) | (std::uint64_t(ra) << 32) | (std::uint64_t(b) << 12) |
         std::uint64_t(rb);
}

}  // namespace

std::vector<int> largest_first(const std::vector<StripItem>& items) {
  std::vector<double> area;
  std::vector<int> order;
  for (size_t i = 0; i < items.size(); ++i) {
    area.push_back(shape_area(items[i].shape));
    for (int c = 0; c < items[i].demand; ++c) order.push_back(static_cast<int>(i));
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return area[a] > area[b]; });
  return order;
}

Clock::time_point deadline_after(Clock::time_point t0, double seconds) {
  return t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

double choose_scale(const std::vector<StripItem>& items, double most) {
  for (const StripItem& item : items) {
    double radius = 0.0;
    for (const Eigen::Vector2d& q : item.shape.outer) radius = std::max(radius, q.norm());
    most = std::max(most, 4.0 * radius);
  }
  return std::exp2(std::floor(std::log2(std::exp2(28) / most)));
}

namespace {

// The ring's box in units: lo x, lo y, hi x, hi y.
std::array<cInt, 4> box_of(const Path& ring) {
  std::array<cInt, 4> box = {std::numeric_limits<cInt>::max(), std::numeric_limits<cInt>::max(),
                             std::numeric_limits<cInt>::min(), std::numeric_limits<cInt>::min()};
  for (const IntPoint& q : ring) {
    box[0] = std::min(box[0], q.X), box[1] = std::min(box[1], q.Y);
    box[2] = std::max(box[2], q.X), box[3] = std::max(box[3], q.Y);
  }
  return box;
}

void set_box(Form& form) {
  const std::array<cInt, 4> box = box_of(form.outer);
  form.lo_x = box[0], form.lo_y = box[1], form.hi_x = box[2], form.hi_y = box[3];
}

// The width and height of the ring's box, in units.
IntPoint extent(const Path& ring) {
  const std::array<cInt, 4> box = box_of(ring);
  return {box[2] - box[0], box[3] - box[1]};
}

}  // namespace

Packer::Packer(const std::vector<StripItem>& items, double scale, double spacing, bool in_holes) {
  forms_.resize(items.size());
  for (size_t i = 0; i < items.size(); ++i) {
    for (double degrees : items[i].rotations_deg) {
      Form form;
      form.whole = true;
      form.part_lo_x = form.part_lo_y = INFINITY;
      form.part_hi_x = form.part_hi_y = -INFINITY;
      const auto units = [&](const Ring& ring, bool counter_clockwise) {
        Path path;
        for (const Eigen::Vector2d& q : ring) {
          const Eigen::Vector2d t = turned(q, degrees) * scale;
          path.emplace_back(std::llround(t.x()), std::llround(t.y()));
          form.whole = form.whole && t.x() == std::round(t.x()) && t.y() == std::round(t.y());
        }
        if (ClipperLib::Orientation(path) != counter_clockwise) ClipperLib::ReversePath(path);
        return path;
      };
      for (const Eigen::Vector2d& q : items[i].shape.outer) {
        const Eigen::Vector2d t = turned(q, degrees) * scale;
        form.part_lo_x = std::min(form.part_lo_x, t.x());
        form.part_hi_x = std::max(form.part_hi_x, t.x());
        form.part_lo_y = std::min(form.part_lo_y, t.y());
        form.part_hi_y = std::max(form.part_hi_y, t.y());
      }
      Paths rings{units(items[i].shape.outer, true)};
      if (in_holes)
        for (const Ring& hole : items[i].shape.holes) rings.push_back(units(hole, false));
      // A grown polygon's points are rounded too: a unit more keeps the spacing whole.
      const double grow = 0.5 * spacing + (form.whole && spacing == 0 ? 0.0 : 1.0);
      if (grow > 0) {
        ClipperLib::ClipperOffset offset(2.0);
        offset.AddPaths(rings, ClipperLib::jtMiter, ClipperLib::etClosedPolygon);
        offset.Execute(rings, std::ceil(grow));
      }
      for (Path& ring : rings) {
        if (!ClipperLib::Orientation(ring)) {
          form.holes.push_back(std::move(ring));
        } else if (form.outer.empty() || ClipperLib::Area(ring) > ClipperLib::Area(form.outer)) {
          form.outer = std::move(ring);
        }
      }
      set_box(form);
      forms_[i].push_back(std::move(form));
    }
  }
  // A hole no copy's box fits in takes nothing: dropped, it costs no no-fit polygons.
  std::vector<IntPoint> sizes;
  for (const auto& rotations : forms_)
    for (const Form& f : rotations) sizes.push_back({f.hi_x - f.lo_x, f.hi_y - f.lo_y});
  for (auto& rotations : forms_)
    for (Form& f : rotations)
      std::erase_if(f.holes, [&](const Path& hole) {
        const IntPoint room = extent(hole);
        return std::none_of(sizes.begin(), sizes.end(), [&](const IntPoint& size) {
          return size.X <= room.X && size.Y <= room.Y;
        });
      });
}

// The offsets that keep the part itself in the frame, a unit to spare where its points are not
// whole (their sums with the offset are rounded).
Packer::InnerFit Packer::inner_fit(const Form& f, const Frame& frame) const {
  const cInt spare = f.whole ? 0 : 1;
  return {static_cast<cInt>(std::ceil(static_cast<double>(frame.x_lo) - f.part_lo_x)) + spare,
          static_cast<cInt>(std::floor(static_cast<double>(frame.x_hi) - f.part_hi_x)) - spare,
          static_cast<cInt>(std::ceil(static_cast<double>(frame.y_lo) - f.part_lo_y)) + spare,
          static_cast<cInt>(std::floor(static_cast<double>(frame.y_hi) - f.part_hi_y)) - spare};
}

bool Packer::fits(int item, const Frame& frame) const {
  return std::any_of(forms_[item].begin(), forms_[item].end(), [&](const Form& f) {
    return !f.outer.empty() && !inner_fit(f, frame).empty();
  });
}

cInt Packer::right_of(const Spot& s) const {
  return s.at.X + static_cast<cInt>(std::ceil(form(s.item, s.rotation).part_hi_x));
}

// Whether the offset q keeps the part in its inner-fit rectangle and clear of every part
// placed, decided exactly on the polygons placed (the no-fit polygons, whose crossings Clipper
// rounds, only propose the offsets to try).
bool Packer::is_free(const IntPoint& q, const Form& f, const InnerFit& fit,
                     const std::vector<Spot>& placed) const {
  if (q.X < fit.x0 || q.X > fit.x1 || q.Y < fit.y0 || q.Y > fit.y1) return false;
  for (const Spot& s : placed) {
    const Form& g = form(s.item, s.rotation);
    if (q.X + f.hi_x <= s.at.X + g.lo_x || s.at.X + g.hi_x <= q.X + f.lo_x ||
        q.Y + f.hi_y <= s.at.Y + g.lo_y || s.at.Y + g.hi_y <= q.Y + f.lo_y)
      continue;
    if (interiors_overlap(f, q, g, s.at)) return false;
  }
  return true;
}

std::optional<Spot> Packer::place_one(int item, const Frame& frame,
                                      const std::vector<Spot>& placed) {
  std::optional<Spot> best;
  double best_right = INFINITY;
  cInt best_y = 0;
  std::vector<IntPoint> candidates;
  for (int r = 0; r < rotations(item); ++r) {
    const Form& f = forms_[item][r];
    const InnerFit fit = inner_fit(f, frame);
    if (f.outer.empty() || fit.empty()) continue;
    // The free region found with each no-fit polygon shrunk by a unit and the inner-fit
    // rectangle grown by one: where parts fit exactly (a part as high as the strip, two
    // squares stacked in it) the true free region has no area, and Clipper drops it.
    ClipperLib::Clipper clipper;
    clipper.AddPath(Path{{fit.x0 - 1, fit.y0 - 1},
                         {fit.x1 + 1, fit.y0 - 1},
                         {fit.x1 + 1, fit.y1 + 1},
                         {fit.x0 - 1, fit.y1 + 1}},
                    ClipperLib::ptSubject, true);
    for (const Spot& s : placed)
      for (const Path& path : shrunk_no_fit(s.item, s.rotation, item, r))
        clipper.AddPath(translated(path, s.at), ClipperLib::ptClip, true);
    Paths free;
    clipper.Execute(ClipperLib::ctDifference, free, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    // The free region's corners and the points a unit around them, best first; the first
    // that is free indeed, by the exact test on the true polygons.
    const double reach = f.part_hi_x;
    candidates.clear();
    for (const Path& path : free)
      for (const IntPoint& corner : path)
        for (cInt dx = -1; dx <= 1; ++dx)
          for (cInt dy = -1; dy <= 1; ++dy) {
            const IntPoint q(corner.X + dx, corner.Y + dy);
            const double right = static_cast<double>(q.X) + reach;
            if (right < best_right || (right == best_right && q.Y < best_y))
              candidates.push_back(q);
          }
    std::sort(candidates.begin(), candidates.end(), [](const IntPoint& a, const IntPoint& b) {
      return a.X != b.X ? a.X < b.X : a.Y < b.Y;
    });
    for (const IntPoint& q : candidates)
      if (is_free(q, f, fit, placed)) {
        best_right = static_cast<double>(q.X) + reach, best_y = q.Y;
        best = Spot{item, r, q};
        break;
      }
  }
  return best;
}

// The no-fit polygon of item b (rotation rb) about item a (rotation ra) at the origin: the
// offsets of b at which the two grown parts overlap, A + (-B). Clipper's sum of two closed
// paths is the boundaries' sum only; with A moved by a point of -B and -B moved by a point of
// A it is the whole (a point of the sum off both lies, by continuity, on the boundaries').
const Paths& Packer::no_fit(int a, int ra, int b, int rb) {
  const std::uint64_t key = key_of(a, ra, b, rb);
  const auto found = no_fit_.find(key);
  if (found != no_fit_.end()) return found->second;
  const Path& pa = forms_[a][ra].outer;
  Path minus_b;
  for (const IntPoint& q : forms_[b][rb].outer) minus_b.emplace_back(-q.X, -q.Y);
  Paths sum;
  ClipperLib::MinkowskiSum(minus_b, pa, sum, true);
  ClipperLib::Clipper clipper;
  clipper.AddPaths(sum, ClipperLib::ptSubject, true);
  clipper.AddPath(translated(pa, minus_b.front()), ClipperLib::ptClip, true);
  Path other = translated(minus_b, pa.front());
  if (!ClipperLib::Orientation(other)) ClipperLib::ReversePath(other);
  clipper.AddPath(other, ClipperLib::ptClip, true);
  Paths united, nfp;
  clipper.Execute(ClipperLib::ctUnion, united, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  // Where the boundaries' sum and a filling part meet along an edge, rounding leaves sliver
  // holes a few units wide (seen: 0.0002 mm by 200 mm on albano), which would let b inside a.
  // A hole so thin is no place for a part either way: dropping it is safe.
  for (const Path& path : united)
    if (ClipperLib::Orientation(path) ||
        2.0 * std::abs(ClipperLib::Area(path)) > kThinnestHole * perimeter(path))
      nfp.push_back(path);
  // Where b fits inside one of a's holes it does not overlap a: those offsets are taken out.
  const IntPoint size(forms_[b][rb].hi_x - forms_[b][rb].lo_x,
                      forms_[b][rb].hi_y - forms_[b][rb].lo_y);
  ClipperLib::Clipper pockets;
  bool any = false;
  for (const Path& hole : forms_[a][ra].holes) {
    const IntPoint room = extent(hole);
    if (size.X > room.X || size.Y > room.Y) continue;
    const Paths fit = inner_fit_of_hole(hole, minus_b);
    pockets.AddPaths(fit, ClipperLib::ptClip, true);
    any = any || !fit.empty();
  }
  if (any) {
    pockets.AddPaths(nfp, ClipperLib::ptSubject, true);
    pockets.Execute(ClipperLib::ctDifference, nfp, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  }
  return no_fit_.emplace(key, std::move(nfp)).first->second;
}

// The offsets of b (given as -B) that put it inside `hole` (clockwise): those that put B's
// first point inside the hole, less those where B meets the hole's boundary (the boundary's sum
// with -B). B is connected, so the rest keep all of it inside.
Paths Packer::inner_fit_of_hole(const Path& hole, const Path& minus_b) const {
  Path region = translated(hole, minus_b.front());
  ClipperLib::ReversePath(region);
  Paths sweep, fit;
  ClipperLib::MinkowskiSum(minus_b, hole, sweep, true);
  ClipperLib::Clipper clipper;
  clipper.AddPath(region, ClipperLib::ptSubject, true);
  clipper.AddPaths(sweep, ClipperLib::ptClip, true);
  clipper.Execute(ClipperLib::ctDifference, fit, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  return fit;
}

// The no-fit polygon shrunk by a unit (its pockets grown by one), to find free regions by.
const Paths& Packer::shrunk_no_fit(int a, int ra, int b, int rb) {
  const std::uint64_t key = key_of(a, ra, b, rb);
  const auto found = shrunk_.find(key);
  if (found != shrunk_.end()) return found->second;
  ClipperLib::ClipperOffset offset(2.0);
  offset.AddPaths(no_fit(a, ra, b, rb), ClipperLib::jtMiter, ClipperLib::etClosedPolygon);
  Paths shrunk;
  offset.Execute(shrunk, -1.0);
  return shrunk_.emplace(key, std::move(shrunk)).first->second;
}

}  // namespace blankflat::nest_detail
