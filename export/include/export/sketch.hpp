#pragma once
// A blank's drawing as a sketch: its contours simplified to polylines and its bend lines, for
// the pictures people look at (the part page's drawing, the batch index's thumbnails) and for
// the report's `sketch` key those pages are drawn from.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <vector>

#include "export/blanks.hpp"

namespace blankflat {

/// A blank's drawing reduced to polylines for pictures people look at, in blank coordinates
/// (mm, y up). Not for cutting: the DXF and SVG carry the exact contours.
struct Sketch {
  Eigen::Vector2d lo = Eigen::Vector2d::Zero(),
                  hi = Eigen::Vector2d::Zero();     ///< exact box of the outer contours
  std::vector<std::vector<Eigen::Vector2d>> outer;  ///< closed, first point not repeated
  std::vector<std::vector<Eigen::Vector2d>> holes;  ///< closed, first point not repeated
  struct Bend {
    Eigen::Vector2d start = Eigen::Vector2d::Zero(), end = Eigen::Vector2d::Zero();
    bool up = true;
  };
  std::vector<Bend> bends;  ///< centre lines
  bool empty() const { return outer.empty(); }
};

struct SketchOptions {
  /// Largest distance of the polylines from the contours, mm; at least `relative_tolerance`
  /// of the blank's larger side, so a big panel does not keep detail no picture shows.
  double tolerance = 0.02;
  double relative_tolerance = 1.0 / 4000.0;
  /// Most points per contour: the tolerance is raised until a contour fits.
  int max_points = 200;
};

/// The blanks' contours (arcs tessellated) simplified with Douglas-Peucker within the
/// tolerance, then coarser where a contour has more than max_points; the bends' centre lines.
Sketch sketch_blanks(const std::vector<Blank>& blanks, const SketchOptions& options = {});

/// The sketch as the report's `sketch` key: {"box_mm": [x0, y0, x1, y1], "outer": [...],
/// "holes": [...]}, each contour one string of "x,y" pairs rounded to 0.01 mm (one line each
/// in an indented report). The bend lines are left out: the report's `bends` hold them.
nlohmann::json sketch_json(const Sketch& sketch);

/// The sketch of a report: its `sketch` key and the lines and directions of its `bends`. An
/// empty sketch when the report has none (reports written before it existed). Throws Error
/// when the key is malformed.
Sketch sketch_of_report(const nlohmann::json& report);

}  // namespace blankflat
