#include "export/sketch.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/geometry.hpp"
#include "simplify.hpp"
#include "writers/html_text.hpp"

namespace blankflat {

using Eigen::Vector2d;
using export_detail::Polyline;
using nlohmann::json;

namespace export_detail {

namespace {

// Douglas-Peucker on points[first..last] (indices modulo the size), keeping both ends; the
// points kept between them are appended to `kept` in order. An explicit stack: a long
// contour would nest too deep for recursion.
void simplify_chain(const Polyline& points, size_t first, size_t last, double tolerance,
                    std::vector<size_t>& kept) {
  const size_t n = points.size();
  std::vector<std::pair<size_t, size_t>> todo = {{first, last}};
  std::vector<size_t> found;
  while (!todo.empty()) {
    const auto [a, b] = todo.back();
    todo.pop_back();
    double worst = -1.0;
    size_t at = a;
    for (size_t i = a + 1; i < b; ++i) {
      const double d = distance_to_segment(points[i % n], points[a % n], points[b % n]);
      if (d > worst) {
        worst = d;
        at = i;
      }
    }
    if (worst > tolerance) {
      found.push_back(at);
      todo.push_back({a, at});
      todo.push_back({at, b});
    }
  }
  std::sort(found.begin(), found.end());
  kept.insert(kept.end(), found.begin(), found.end());
}

}  // namespace

Polyline simplify_closed(const Polyline& points, double tolerance) {
  const size_t n = points.size();
  if (n <= 4) return points;
  size_t far = 0;
  for (size_t i = 1; i < n; ++i) {
    if ((points[i] - points[0]).squaredNorm() > (points[far] - points[0]).squaredNorm()) far = i;
  }
  if (far == 0) return {points[0]};  // every point the same
  std::vector<size_t> kept = {0};
  for (const auto& [a, b] : {std::pair(size_t{0}, far), std::pair(far, n)}) {
    size_t middle = a;
    double worst = -1.0;
    for (size_t i = a + 1; i < b; ++i) {
      const double d = distance_to_segment(points[i], points[a], points[b % n]);
      if (d > worst) {
        worst = d;
        middle = i;
      }
    }
    if (middle != a) {
      simplify_chain(points, a, middle, tolerance, kept);
      kept.push_back(middle);
      simplify_chain(points, middle, b, tolerance, kept);
    }
    if (b < n) kept.push_back(b);
  }
  Polyline out;
  for (size_t i : kept) out.push_back(points[i]);
  return out;
}

Polyline simplify_to(const Polyline& points, double tolerance, int max_points) {
  Polyline out = simplify_closed(points, tolerance);
  while (static_cast<int>(out.size()) > std::max(max_points, 4)) {
    tolerance *= 1.5;
    out = simplify_closed(points, tolerance);
  }
  return out;
}

}  // namespace export_detail

namespace {

using export_detail::short_number;
using export_detail::simplify_to;

std::string points_text(const Polyline& points) {
  std::string text;
  for (const Vector2d& p : points) {
    if (!text.empty()) text += ' ';
    text += short_number(p.x(), 2) + ',' + short_number(p.y(), 2);
  }
  return text;
}

Polyline parse_points(const std::string& text) {
  Polyline points;
  const char* at = text.c_str();
  while (true) {
    while (*at == ' ') ++at;
    if (*at == '\0') break;
    char* end = nullptr;
    const double x = std::strtod(at, &end);
    if (end == at || *end != ',')
      throw Error("the report's sketch has a malformed point near '" +
                  std::string(at).substr(0, 20) + "'");
    at = end + 1;
    const double y = std::strtod(at, &end);
    if (end == at || !std::isfinite(x) || !std::isfinite(y)) {
      throw Error("the report's sketch has a malformed point near '" +
                  std::string(at).substr(0, 20) + "'");
    }
    points.emplace_back(x, y);
    at = end;
  }
  return points;
}

std::vector<Polyline> parse_contours(const json& sketch, const char* key) {
  std::vector<Polyline> contours;
  if (!sketch.contains(key)) return contours;
  if (!sketch[key].is_array())
    throw Error(std::string("the report's sketch.") + key + " is not a list of contours");
  for (const json& item : sketch[key]) {
    if (!item.is_string())
      throw Error(std::string("the report's sketch.") + key + " holds something not a contour");
    contours.push_back(parse_points(item.get<std::string>()));
  }
  return contours;
}

}  // namespace

Sketch sketch_blanks(const std::vector<Blank>& blanks, const SketchOptions& options) {
  Sketch sketch;
  if (blanks.empty()) return sketch;
  sketch.lo = Vector2d::Constant(INFINITY);
  sketch.hi = Vector2d::Constant(-INFINITY);
  for (const Blank& blank : blanks) {
    const auto [lo, hi] = bounding_box(blank.outer);
    sketch.lo = sketch.lo.cwiseMin(lo);
    sketch.hi = sketch.hi.cwiseMax(hi);
  }
  const double tolerance =
      std::max(options.tolerance, options.relative_tolerance * (sketch.hi - sketch.lo).maxCoeff());
  const auto simplified = [&](const Contour& c) {
    return simplify_to(tessellate(c, tolerance / 4.0), tolerance, options.max_points);
  };
  for (const Blank& blank : blanks) {
    sketch.outer.push_back(simplified(blank.outer));
    for (const Contour& hole : blank.holes) sketch.holes.push_back(simplified(hole));
    for (const BendLine& line : blank.bend_lines)
      sketch.bends.push_back({line.start, line.end, line.up});
  }
  return sketch;
}

json sketch_json(const Sketch& sketch) {
  json outer = json::array(), holes = json::array();
  for (const Polyline& c : sketch.outer) outer.push_back(points_text(c));
  for (const Polyline& c : sketch.holes) holes.push_back(points_text(c));
  const auto r = [](double v) { return std::round(v * 1000.0) / 1000.0; };
  return {{"box_mm", {r(sketch.lo.x()), r(sketch.lo.y()), r(sketch.hi.x()), r(sketch.hi.y())}},
          {"outer", outer},
          {"holes", holes}};
}

Sketch sketch_of_report(const json& report) {
  Sketch sketch;
  if (!report.is_object() || !report.contains("sketch")) return sketch;
  const json& j = report["sketch"];
  if (!j.is_object()) throw Error("the report's sketch is not an object");
  const json box = j.value("box_mm", json());
  if (!box.is_array() || box.size() != 4 ||
      !std::all_of(box.begin(), box.end(), [](const json& v) { return v.is_number(); })) {
    throw Error("the report's sketch.box_mm is not [x0, y0, x1, y1]");
  }
  sketch.lo = {box[0].get<double>(), box[1].get<double>()};
  sketch.hi = {box[2].get<double>(), box[3].get<double>()};
  sketch.outer = parse_contours(j, "outer");
  sketch.holes = parse_contours(j, "holes");
  for (const json& bend : report.value("bends", json::array())) {
    const json line = bend.value("line", json());
    if (!line.is_array() || line.size() != 2) continue;  // a bend without a line in the blank
    try {
      sketch.bends.push_back({{line[0][0].get<double>(), line[0][1].get<double>()},
                              {line[1][0].get<double>(), line[1][1].get<double>()},
                              bend.value("direction", "up") == "up"});
    } catch (const json::exception&) {
      throw Error("the report has a bend line that is not [[x, y], [x, y]]");
    }
  }
  return sketch;
}

}  // namespace blankflat
