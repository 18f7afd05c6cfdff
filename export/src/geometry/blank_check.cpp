// check_blank: a blank's contours checked for crossings (CGAL's box intersection over their
// segments, its exact predicates), orientation and nesting.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>
#include <fmt/format.h>

#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "core/error.hpp"
#include "export/blanks.hpp"

namespace blankflat {

using Eigen::Vector2d;

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

struct Piece {
  K::Segment_2 segment;
  int contour;
  int index;
  int count;  // segments in its contour
};

// Holes are numbered from 0, like everything else the user is told of; contour 0 is the outline.
std::string contour_name(int contour) {
  return contour == 0 ? "the outer contour" : fmt::format("hole {}", contour - 1);
}

}  // namespace

void check_blank(const Blank& blank, double tolerance, const std::string& name) {
  if (!(signed_area(blank.outer) > 0.0)) {
    throw Error(name +
                    ": the flat pattern's outline runs clockwise, so the flattening turned it over "
                    "or folded it "
                    "onto itself and no blank of it is right; develop fewer faces at a time with "
                    "--faces, or repair the "
                    "surface in the CAD system",
                ErrorCode::folded);
  }
  std::vector<std::vector<Vector2d>> polygons;
  polygons.push_back(tessellate(blank.outer, tolerance / 4.0));
  for (size_t h = 0; h < blank.holes.size(); ++h) {
    if (!(signed_area(blank.holes[h]) < 0.0)) {
      throw Error(
          fmt::format("{}: hole {} does not run clockwise; the flat pattern is broken", name, h),
          ErrorCode::folded);
    }
    polygons.push_back(tessellate(blank.holes[h], tolerance / 4.0));
  }

  std::vector<Piece> pieces;
  for (size_t c = 0; c < polygons.size(); ++c) {
    const auto& p = polygons[c];
    const int n = static_cast<int>(p.size());
    for (int i = 0; i < n; ++i) {
      const Vector2d& a = p[i];
      const Vector2d& b = p[(i + 1) % n];
      pieces.push_back({K::Segment_2(K::Point_2(a.x(), a.y()), K::Point_2(b.x(), b.y())),
                        static_cast<int>(c), i, n});
    }
  }
  using Box = CGAL::Box_intersection_d::Box_with_handle_d<double, 2, const Piece*>;
  std::vector<Box> boxes;
  boxes.reserve(pieces.size());
  for (const Piece& piece : pieces) boxes.emplace_back(piece.segment.bbox(), &piece);

  // Keep the first fault in contour/segment order so the message does not depend on the sweep.
  std::optional<std::tuple<int, int, int, int>> fault;
  K::Point_2 where;
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& x, const Box& y) {
    const Piece* a = x.handle();
    const Piece* b = y.handle();
    if (a->contour > b->contour || (a->contour == b->contour && a->index > b->index))
      std::swap(a, b);
    const bool neighbours =
        a->contour == b->contour &&
        (b->index == a->index + 1 || (a->index == 0 && b->index == a->count - 1));
    bool bad;
    if (neighbours) {
      // Consecutive segments share one end; anything more is a fold-back overlap.
      const auto meet = CGAL::intersection(a->segment, b->segment);
      bad = meet && boost::get<K::Segment_2>(&*meet) != nullptr;
    } else {
      bad = CGAL::do_intersect(a->segment, b->segment);
    }
    if (!bad) return;
    const auto key = std::make_tuple(a->contour, a->index, b->contour, b->index);
    if (!fault || key < *fault) {
      fault = key;
      where = a->segment.source();
    }
  });
  if (fault) {
    const int ca = std::get<0>(*fault);
    const int cb = std::get<2>(*fault);
    const std::string what = ca == cb
                                 ? contour_name(ca) + " crosses itself"
                                 : contour_name(cb) + " touches or crosses " + contour_name(ca);
    throw Error(
        fmt::format(
            "{}: {} near ({:.3f}, {:.3f}) mm, so the flat pattern overlaps itself and "
            "cannot be cut from one sheet; cut the part into pieces or check the flattening",
            name, what, CGAL::to_double(where.x()), CGAL::to_double(where.y())),
        ErrorCode::folded);
  }
  // Without crossings, one point decides whether a hole is inside the outline and not nested.
  for (size_t h = 1; h < polygons.size(); ++h) {
    if (!inside(polygons[h][0], polygons[0])) {
      throw Error(fmt::format("{}: {} lies outside the outer contour; the flat pattern is broken",
                              name, contour_name(static_cast<int>(h))),
                  ErrorCode::folded);
    }
    for (size_t g = 1; g < polygons.size(); ++g) {
      if (g != h && inside(polygons[h][0], polygons[g])) {
        throw Error(
            fmt::format("{}: {} lies inside {}; the flat pattern is broken", name,
                        contour_name(static_cast<int>(h)), contour_name(static_cast<int>(g))),
            ErrorCode::folded);
      }
    }
  }
}

}  // namespace blankflat
