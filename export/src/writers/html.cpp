#include "export/html.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <ostream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/geometry.hpp"
#include "forming/limits.hpp"
#include "page_style.hpp"

namespace blankflat {

namespace fs = std::filesystem;
using Eigen::Vector2d;
using nlohmann::json;
using Polyline = std::vector<Vector2d>;

std::string escape_markup(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

namespace {

// `v` with at most `decimals` decimals and no trailing zeros: "102.57", "40", "-0.5".
std::string short_number(double v, int decimals) {
  std::string text = fmt::format("{:.{}f}", v, decimals);
  if (text.find('.') != std::string::npos) {
    text.erase(text.find_last_not_of('0') + 1);
    if (text.back() == '.') text.pop_back();
  }
  return text == "-0" ? "0" : text;
}

// Percent-encodes a '/'-separated relative path for an href: every byte but unreserved ones
// and '/', so names with '#', '?', '%', spaces or quotes still lead to their file.
std::string url_path(const std::string& path) {
  std::string out;
  for (unsigned char c : path) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~' || c == '/') {
      out += static_cast<char>(c);
    } else {
      out += fmt::format("%{:02X}", c);
    }
  }
  return out;
}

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

// A closed polyline within `tolerance` of `points`, split at the point farthest from the
// first; both halves keep their farthest point, so even a coarse circle stays a quadrilateral.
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

// simplify_closed with the tolerance raised until at most `max_points` remain.
Polyline simplify_to(const Polyline& points, double tolerance, int max_points) {
  Polyline out = simplify_closed(points, tolerance);
  while (static_cast<int>(out.size()) > std::max(max_points, 4)) {
    tolerance *= 1.5;
    out = simplify_closed(points, tolerance);
  }
  return out;
}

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

// A number from a nested path of keys, when it is there and a number.
std::optional<double> number_at(const json& j, std::initializer_list<const char*> keys) {
  const json* at = &j;
  for (const char* key : keys) {
    if (!at->is_object() || !at->contains(key)) return std::nullopt;
    at = &(*at)[key];
  }
  if (!at->is_number()) return std::nullopt;
  return at->get<double>();
}

std::string fixed(std::optional<double> v, int decimals, const char* unit = "") {
  if (!v) return "\u2014";
  return fmt::format("{:.{}f}{}", *v, decimals, unit);
}

// A round length for a scale bar: 1, 2 or 5 times a power of ten, not above `most`.
double round_length(double most) {
  const double power = std::pow(10.0, std::floor(std::log10(most)));
  for (const double step : {5.0, 2.0, 1.0}) {
    if (step * power <= most) return step * power;
  }
  return power;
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

namespace {

// The part page's drawing: the sketch at 1 user unit per mm, y turned down, the box's
// corner at the margin, then a strip for the scale bar.
std::string drawing_svg(const Sketch& sketch, double margin) {
  const Vector2d size = sketch.hi - sketch.lo;
  const double larger = std::max(size.maxCoeff(), 1.0);
  const double font = larger / 40.0;
  const double strip = 3.5 * font;
  const double width = size.x() + 2.0 * margin;
  const double height = size.y() + 2.0 * margin + strip;
  const auto map = [&](const Vector2d& p) {
    return Vector2d(p.x() - sketch.lo.x() + margin, sketch.hi.y() - p.y() + margin);
  };
  const auto d_of = [&](const std::vector<Polyline>& contours) {
    std::string d;
    for (const Polyline& c : contours) {
      for (size_t i = 0; i < c.size(); ++i) {
        const Vector2d q = map(c[i]);
        d += fmt::format("{}{} {}", i == 0 ? "M" : "L", short_number(q.x(), 3),
                         short_number(q.y(), 3));
      }
      if (!c.empty()) d += "Z";
    }
    return d;
  };
  // On screen it fits a box of 960 x 560 px (narrower windows shrink it, keeping its shape).
  const double px = std::min(960.0 / width, 560.0 / height);
  std::string svg = fmt::format(
      "<svg id=\"drawing\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {0} {1}\" "
      "width=\"{5}\" "
      "height=\"{6}\" data-width-mm=\"{2}\" data-height-mm=\"{3}\" data-margin-mm=\"{4}\" "
      "role=\"img\" "
      "aria-label=\"the blank, sizes in mm\">\n",
      short_number(width, 3), short_number(height, 3), short_number(size.x(), 3),
      short_number(size.y(), 3), short_number(margin, 3), std::lround(width * px),
      std::lround(height * px));
  svg += fmt::format("<path class=\"outline\" fill-rule=\"evenodd\" d=\"{}{}\"/>\n",
                     d_of(sketch.outer), d_of(sketch.holes));
  if (!sketch.holes.empty())
    svg += fmt::format("<path class=\"holes\" d=\"{}\"/>\n", d_of(sketch.holes));
  const std::string dash = short_number(larger / 60.0, 3), gap = short_number(larger / 200.0, 3);
  for (size_t i = 0; i < sketch.bends.size(); ++i) {
    const Sketch::Bend& bend = sketch.bends[i];
    const Vector2d a = map(bend.start), b = map(bend.end), mid = 0.5 * (a + b);
    svg += fmt::format(
        "<line class=\"{0}\" x1=\"{1}\" y1=\"{2}\" x2=\"{3}\" y2=\"{4}\" stroke-dasharray=\"{5} "
        "{6} {6} {6}\"/>"
        "<text class=\"bend-no\" x=\"{7}\" y=\"{8}\" font-size=\"{9}\">{10}</text>\n",
        bend.up ? "bend up" : "bend down", short_number(a.x(), 3), short_number(a.y(), 3),
        short_number(b.x(), 3), short_number(b.y(), 3), dash, gap,
        short_number(mid.x() + 0.4 * font, 3), short_number(mid.y() - 0.4 * font, 3),
        short_number(font, 3), i);
  }
  // The scale bar: a round length near a quarter of the drawing, ticks at its ends and middle.
  const double bar = round_length(std::max(size.x(), 1.0) / 4.0);
  const double y = size.y() + 2.0 * margin + 1.2 * font;
  const double x0 = margin, x1 = margin + bar;
  svg += fmt::format(
      "<g id=\"drawing-scale\" data-mm=\"{0}\"><line id=\"drawing-scale-bar\" x1=\"{1}\" "
      "y1=\"{2}\" x2=\"{3}\" y2=\"{2}\"/>",
      short_number(bar, 6), short_number(x0, 3), short_number(y, 3), short_number(x1, 3));
  for (const double x : {x0, 0.5 * (x0 + x1), x1}) {
    svg += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\"/>", short_number(x, 3),
                       short_number(y - 0.5 * font, 3), short_number(y + 0.5 * font, 3));
  }
  svg += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{}\">{} mm</text></g>\n",
                     short_number(x1 + 0.6 * font, 3), short_number(y + 0.35 * font, 3),
                     short_number(font, 3), short_number(bar, 6));
  return svg + "</svg>\n";
}

// The strain SVG file's text as an element for inline HTML: without its XML declaration.
std::string inline_svg(const std::string& text) {
  const size_t start = text.find("<svg");
  return start == std::string::npos ? std::string() : text.substr(start);
}

std::string text_at(const json& j, const char* key) {
  return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string();
}

}  // namespace

void write_part_page(std::ostream& out, const json& report, const PartFiles& files,
                     const std::string& strain_svg, const PartPageOptions& options) {
  const std::string input = text_at(report, "input");
  const std::string name = input.empty() ? "part" : fs::path(input).filename().string();
  const Sketch sketch = sketch_of_report(report);
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      << "<title>" << escape_markup(name) << " \u2014 blankflat</title>\n<style>\n"
      << export_detail::kPageStyle
      << "#drawing{display:block;max-width:100%;height:auto;border:1px solid "
         "#ddd;background:#fafafa}\n"
         "#drawing .outline{fill:#e3ebf5;stroke:#000}#drawing .holes{fill:none;stroke:#d01c1c}\n"
         "#drawing path,#drawing line{stroke-width:1.5px;vector-effect:non-scaling-stroke}\n"
         "#drawing .bend.up{stroke:#1a9850}#drawing .bend.down{stroke:#2166ac}#drawing "
         ".bend-no{fill:#333}\n"
         "#drawing #drawing-scale line{stroke:#000}#drawing "
         "text{font-family:system-ui,sans-serif}\n"
         ".strain svg{display:block;width:760px;max-width:100%;height:auto}\n"
         "img.fld{display:block;width:760px;max-width:100%;height:auto}\n"
         "ul.warnings li{margin:.3em 0}\n</style>\n</head>\n<body>\n";
  out << "<h1>" << escape_markup(name) << "</h1>\n";
  if (!input.empty()) out << "<p class=\"muted\">" << escape_markup(input) << "</p>\n";

  const auto box_side = [&](int i) -> std::optional<double> {
    if (!report.contains("blank") || !report["blank"].contains("bbox_mm")) return std::nullopt;
    const json& box = report["blank"]["bbox_mm"];
    return box.is_array() && box.size() == 2 && box[i].is_number()
               ? std::optional(box[i].get<double>())
               : std::nullopt;
  };
  const auto row = [&](const std::string& label, const std::string& value) {
    out << "<tr><th>" << label << "</th><td class=\"n\">" << value << "</td></tr>\n";
  };
  out << "<table id=\"figures\">\n";
  row("blank size", fixed(box_side(0), 2) + " \u00d7 " + fixed(box_side(1), 2) + " mm");
  const json min_rect =
      report.contains("blank") ? report["blank"].value("min_rect_mm", json()) : json();
  if (min_rect.is_array() && min_rect.size() == 2 && min_rect[0].is_number() &&
      min_rect[1].is_number()) {
    row("smallest sheet", fixed(min_rect[0].get<double>(), 2) + " \u00d7 " +
                              fixed(min_rect[1].get<double>(), 2) + " mm");
  }
  row("area", fixed(number_at(report, {"blank", "area_mm2"}), 1, " mm\u00b2"));
  row("cut length", fixed(number_at(report, {"blank", "cut_length_mm"}), 1, " mm"));
  row("thickness", fixed(number_at(report, {"sheet", "thickness_mm"}), 3, " mm"));
  row("bends", fixed(number_at(report, {"blank", "bend_count"}), 0));
  // A drawn blank's strain is the forming's, by design; its thinning is in the forming table
  // (the flat pattern's own "thinning" would name the wall's thickening so).
  const bool formed = report.contains("forming");
  row(formed ? "forming strain rms / max" : "strain rms / max",
      fixed(number_at(report, {"distortion", "strain_rms_percent"}), 4) + " / " +
          fixed(number_at(report, {"distortion", "strain_max_percent"}), 4, " %"));
  if (!formed) {
    row("thinning max", fixed(number_at(report, {"distortion", "thinning_max_percent"}), 4, " %"));
    row("area change", fixed(number_at(report, {"distortion", "area_change_percent"}), 4, " %"));
  }
  if (report.contains("timings") && report["timings"].is_object()) {
    double total = 0.0;
    for (const auto& [key, value] : report["timings"].items())
      total += value.is_number() ? value.get<double>() : 0.0;
    row("time", fmt::format("{:.2f} s", total));
  }
  out << "</table>\n";

  out << "<h2>Blank</h2>\n";
  if (sketch.empty()) {
    out << "<p class=\"muted\">No drawing: the report has no sketch"
        << (files.svg.empty()
                ? ""
                : "; see <a href=\"" + escape_markup(url_path(files.svg)) + "\">the SVG</a>")
        << ".</p>\n";
  } else {
    out << drawing_svg(sketch, options.drawing_margin_mm)
        << "<p class=\"muted\">Outline black, holes red, bend centre lines green (up) and blue "
           "(down), numbered as in "
           "the table below. Simplified for viewing; cut from the DXF.</p>\n";
  }

  out << "<h2>Strain</h2>\n<div class=\"strain\">\n";
  if (!strain_svg.empty() && strain_svg.size() <= options.inline_strain_bytes &&
      !inline_svg(strain_svg).empty()) {
    out << inline_svg(strain_svg);
  } else if (!files.strain_svg.empty()) {
    out << "<p><a href=\"" << escape_markup(url_path(files.strain_svg)) << "\">"
        << escape_markup(files.strain_svg) << "</a> (the strain map, too large to show here)</p>\n";
  } else {
    out << "<p class=\"muted\">No strain map was written (--strain-map writes one).</p>\n";
  }
  out << "</div>\n";

  // A one-step blank's forming figures, its forming limit diagram beside them when written.
  if (report.contains("forming") && report["forming"].is_object()) {
    const json& forming = report["forming"];
    const auto figure = [&](const char* key, int digits, const char* unit) {
      return fixed(number_at(report, {"forming", key}), digits, unit);
    };
    out << "<h2>Forming</h2>\n<table id=\"forming\">\n";
    row("material", escape_markup(text_at(forming, "material")));
    row("thickness before forming", figure("thickness_mm", 3, " mm"));
    row("thickness min / max",
        figure("thickness_min_mm", 3, "") + " / " + figure("thickness_max_mm", 3, " mm"));
    row("thinning max / thickening max",
        figure("thinning_max_percent", 1, "") + " / " + figure("thickening_max_percent", 1, " %"));
    row("major strain max (minor there)", figure("major_strain_max", 3, "") + " (" +
                                              figure("minor_strain_at_major_max", 3, "") + ")");
    row("FLC0 (engineering)", figure("flc0_percent", 1, " %"));
    row("draw-in restraint", figure("restraint_n_per_mm", 0, " N/mm"));
    for (int z = 0; z < kFormingZoneCount; ++z) {
      const std::string zone(zone_name(static_cast<FormingZone>(z)));
      std::string label = "zone: " + zone;
      std::replace(label.begin(), label.end(), '_', ' ');
      std::optional<double> share = number_at(report, {"forming", "zones", zone.c_str()});
      if (share) *share *= 100.0;
      row(label, fixed(share, 1, " % of the area"));
    }
    out << "</table>\n";
    if (!files.fld_svg.empty())
      out << "<p><img class=\"fld\" src=\"" << escape_markup(url_path(files.fld_svg))
          << "\" alt=\"the forming limit diagram\"></p>\n";
    if (!files.zones_svg.empty())
      out << "<p><img class=\"fld\" src=\"" << escape_markup(url_path(files.zones_svg))
          << "\" alt=\"the part coloured by forming zone\"></p>\n";
  }

  const json bends = report.value("bends", json::array());
  out << "<h2>Bends (" << bends.size() << ")</h2>\n";
  if (bends.empty()) {
    out << "<p class=\"muted\">None.</p>\n";
  } else {
    out << "<table id=\"bends\">\n<tr><th>#</th><th>blank</th><th>shape</th><th class=\"n\">angle "
           "\u00b0</th>"
           "<th class=\"n\">inner radius mm</th><th>direction</th><th class=\"n\">K</th>"
           "<th class=\"n\">allowance mm</th><th class=\"n\">deduction mm</th><th "
           "class=\"n\">length mm</th></tr>\n";
    int index = 0;  // from 0, as the report's bends and the sketch number them
    for (const json& bend : bends) {
      const auto cell = [&](const char* key, int decimals) {
        return "<td class=\"n\">" + fixed(number_at(bend, {key}), decimals) + "</td>";
      };
      out << "<tr><td>" << index++ << "</td>" << cell("blank", 0) << "<td>"
          << escape_markup(text_at(bend, "shape")) << "</td>" << cell("angle_deg", 2)
          << cell("inner_radius_mm", 3) << "<td>" << escape_markup(text_at(bend, "direction"))
          << "</td>" << cell("k_factor", 3) << cell("allowance_mm", 3) << cell("deduction_mm", 3)
          << cell("length_mm", 2) << "</tr>\n";
    }
    out << "</table>\n";
  }

  out << "<h2>Cut list</h2>\n<table id=\"cut-list\">\n";
  const json cut = report.value("cut_list", json::object());
  // The cut list in the order a shop reads it, then any key a newer report adds.
  std::vector<std::string> keys = {"bends",        "holes",       "cutouts",  "outer_cut_mm",
                                   "inner_cut_mm", "min_rect_mm", "area_mm2", "thickness_mm",
                                   "mass_kg",      "warnings"};
  for (const auto& [key, value] : cut.items()) {
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
  }
  for (const std::string& key : keys) {
    if (!cut.contains(key)) continue;
    const json& value = cut[key];
    std::string text;
    if (value.is_array()) {
      for (const json& v : value)
        text += (text.empty() ? "" : " \u00d7 ") +
                (v.is_number() ? fixed(v.get<double>(), 2) : v.dump());
    } else if (value.is_number_float()) {
      text = fixed(value.get<double>(), key == "mass_kg" ? 4 : 2);
    } else {
      text = value.is_null()     ? "\u2014"
             : value.is_string() ? value.get<std::string>()
                                 : value.dump();
    }
    std::string label = key;
    std::replace(label.begin(), label.end(), '_', ' ');
    out << "<tr><th>" << escape_markup(label) << "</th><td class=\"n\">" << escape_markup(text)
        << "</td></tr>\n";
  }
  out << "</table>\n";

  const json warnings = report.value("warnings", json::array());
  out << "<h2>Warnings (" << warnings.size() << ")</h2>\n";
  if (warnings.empty()) {
    out << "<p class=\"muted\">None.</p>\n";
  } else {
    out << "<ul class=\"warnings\">\n";
    for (const json& w : warnings)
      out << "<li>" << escape_markup(w.is_string() ? w.get<std::string>() : w.dump()) << "</li>\n";
    out << "</ul>\n";
  }

  out << "<h2>Files</h2>\n<ul id=\"files\">\n";
  for (const auto& [file, what] :
       {std::pair(files.dxf, "the drawing for cutting (DXF, mm)"),
        std::pair(files.svg, "the drawing at true size (SVG)"),
        std::pair(files.strain_svg, "the strain map (SVG)"),
        std::pair(files.fld_svg, "the forming limit diagram (SVG)"),
        std::pair(files.zones_svg, "the part coloured by forming zone (SVG)"),
        std::pair(files.flat_obj, "the flat mesh (OBJ)"),
        std::pair(files.flat_ply, "the flat mesh with strains (PLY)"),
        std::pair(files.json, "the report (JSON)")}) {
    if (file.empty()) continue;
    out << "<li><a href=\"" << escape_markup(url_path(file)) << "\">" << escape_markup(file)
        << "</a> " << what << "</li>\n";
  }
  out << "</ul>\n</body>\n</html>\n";
}

void write_part_page(const fs::path& path, const json& report, const PartFiles& files,
                     const PartPageOptions& options) {
  std::string strain;
  if (!files.strain_svg.empty()) {
    const fs::path strain_path = path.parent_path() / files.strain_svg;
    std::error_code ec;
    const auto size = fs::file_size(strain_path, ec);
    if (!ec && size <= options.inline_strain_bytes) {
      std::ifstream in(strain_path, std::ios::binary);
      strain.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
  }
  write_file_atomically(
      path, [&](std::ostream& out) { write_part_page(out, report, files, strain, options); });
}

namespace {

// Whole numbers into path data, a separator only where the grammar needs one.
void append_int(std::string& d, long v) {
  if (!d.empty() && v >= 0 && std::isdigit(static_cast<unsigned char>(d.back()))) d += ' ';
  d += std::to_string(v);
}

// The thumbnail: the sketch scaled so its larger side is `units` whole units, each contour
// simplified again in those units, holes beyond the point budget dropped (smallest first).
std::string thumbnail_svg(const Sketch& sketch, const IndexOptions& options) {
  const Vector2d size = sketch.hi - sketch.lo;
  const double larger = size.maxCoeff();
  if (sketch.empty() || !(larger > 0.0)) return {};
  const double scale = options.thumbnail_units / larger;
  const auto to_units = [&](const Polyline& contour) {
    Polyline p;
    for (const Vector2d& q : contour) {
      p.emplace_back(std::round((q.x() - sketch.lo.x()) * scale),
                     std::round((sketch.hi.y() - q.y()) * scale));
    }
    Polyline unique;
    for (const Vector2d& q : p) {
      if (unique.empty() || q != unique.back()) unique.push_back(q);
    }
    while (unique.size() > 1 && unique.front() == unique.back()) unique.pop_back();
    return simplify_to(unique, 0.5, options.thumbnail_contour_points);
  };
  int budget = options.thumbnail_points;
  const auto path = [&](const Polyline& c) {
    std::string d = "M";
    append_int(d, std::lround(c[0].x()));
    append_int(d, std::lround(c[0].y()));
    if (c.size() > 1) d += 'l';
    for (size_t i = 1; i < c.size(); ++i) {
      append_int(d, std::lround(c[i].x() - c[i - 1].x()));
      append_int(d, std::lround(c[i].y() - c[i - 1].y()));
    }
    budget -= static_cast<int>(c.size());
    return d + "z";
  };
  std::string outer, holes, up, down;
  for (const Polyline& c : sketch.outer) {
    const Polyline p = to_units(c);
    if (!p.empty() && (outer.empty() || static_cast<int>(p.size()) <= budget)) outer += path(p);
  }
  std::vector<const Polyline*> by_size;
  for (const Polyline& c : sketch.holes) by_size.push_back(&c);
  const auto extent = [](const Polyline* c) {
    Vector2d lo = Vector2d::Constant(INFINITY), hi = Vector2d::Constant(-INFINITY);
    for (const Vector2d& p : *c) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    return c->empty() ? 0.0 : (hi - lo).squaredNorm();
  };
  std::stable_sort(by_size.begin(), by_size.end(),
                   [&](const Polyline* a, const Polyline* b) { return extent(a) > extent(b); });
  for (const Polyline* c : by_size) {
    const Polyline p = to_units(*c);
    if (p.size() < 3 || static_cast<int>(p.size()) > budget) continue;
    holes += path(p);
  }
  for (const Sketch::Bend& bend : sketch.bends) {
    std::string& d = bend.up ? up : down;
    d += 'M';
    append_int(d, std::lround((bend.start.x() - sketch.lo.x()) * scale));
    append_int(d, std::lround((sketch.hi.y() - bend.start.y()) * scale));
    d += 'L';
    append_int(d, std::lround((bend.end.x() - sketch.lo.x()) * scale));
    append_int(d, std::lround((sketch.hi.y() - bend.end.y()) * scale));
  }
  const long w = std::lround(size.x() * scale), h = std::lround(size.y() * scale);
  const double px =
      std::min(options.thumbnail_width_px / (w + 6.0), options.thumbnail_height_px / (h + 6.0));
  std::string svg = fmt::format("<svg viewBox=\"-3 -3 {} {}\" width=\"{}\" height=\"{}\">", w + 6,
                                h + 6, std::lround((w + 6) * px), std::lround((h + 6) * px));
  svg += "<path class=\"o\" d=\"" + outer + holes + "\"/>";
  if (!holes.empty()) svg += "<path class=\"h\" d=\"" + holes + "\"/>";
  if (!up.empty()) svg += "<path class=\"u\" d=\"" + up + "\"/>";
  if (!down.empty()) svg += "<path class=\"d\" d=\"" + down + "\"/>";
  return svg + "</svg>";
}

std::string duration(double seconds) {
  if (seconds < 120.0) return fmt::format("{:.1f} s", seconds);
  const long whole = std::lround(seconds);
  if (whole < 7200) return fmt::format("{} min {:02d} s", whole / 60, whole % 60);
  return fmt::format("{} h {:02d} min", whole / 3600, (whole % 3600) / 60);
}

// Sorting and filtering: rows are reordered in place; data-v holds a numeric cell's value
// ("" for unknown, sorted last either way).
constexpr const char* kIndexScript = R"(<script>
(function () {
  var table = document.getElementById('parts'), body = table.tBodies[0], heads = table.tHead.rows[0].cells;
  var rows = Array.prototype.slice.call(body.rows), sorted = null;
  function column(key) { for (var i = 0; i < heads.length; i++) if (heads[i].getAttribute('data-key') === key) return i; return -1; }
  function value(row, i, text) {
    var cell = row.cells[i], v = cell.getAttribute('data-v');
    if (text) return (v === null ? cell.textContent : v).toLowerCase();
    return v === null || v === '' ? null : parseFloat(v);
  }
  function sort(key, dir) {
    var i = column(key);
    if (i < 0) return;
    var text = heads[i].getAttribute('data-type') === 'text';
    rows.sort(function (a, b) {
      var x = value(a, i, text), y = value(b, i, text);
      if (x === null || y === null) return x === null ? (y === null ? 0 : 1) : -1;
      return (x < y ? -1 : x > y ? 1 : 0) * dir;
    });
    rows.forEach(function (r) { body.appendChild(r); });
    for (var j = 0; j < heads.length; j++) heads[j].removeAttribute('aria-sort');
    heads[i].setAttribute('aria-sort', dir > 0 ? 'ascending' : 'descending');
    sorted = {key: key, dir: dir};
  }
  var status = document.getElementById('status'), search = document.getElementById('search');
  function filter() {
    var s = status.value, q = search.value.toLowerCase();
    rows.forEach(function (r) {
      r.hidden = !((s === '' || r.getAttribute('data-status') === s) && (q === '' || r.textContent.toLowerCase().indexOf(q) >= 0));
    });
  }
  function fromHash() {
    location.hash.replace(/^#/, '').split('&').forEach(function (part) {
      var kv = part.split('='), v = decodeURIComponent(kv[1] || '');
      if (kv[0] === 'sort' && v) sort(v.replace(/^-/, ''), v.charAt(0) === '-' ? -1 : 1);
      if (kv[0] === 'status') status.value = v;
      if (kv[0] === 'q') search.value = v;
    });
    filter();
  }
  for (var j = 0; j < heads.length; j++) {
    if (!heads[j].hasAttribute('data-key')) continue;
    heads[j].addEventListener('click', function () {
      var key = this.getAttribute('data-key');
      sort(key, sorted && sorted.key === key ? -sorted.dir : 1);
    });
  }
  status.addEventListener('change', filter);
  search.addEventListener('input', filter);
  body.addEventListener('click', function (e) {
    var row = e.target.closest('tr');
    if (row && row.getAttribute('data-href') && !e.target.closest('a')) location.href = row.getAttribute('data-href');
  });
  window.addEventListener('hashchange', fromHash);
  document.getElementById('controls').hidden = false;
  fromHash();
})();
</script>
)";

}  // namespace

void write_batch_index(std::ostream& out, const std::vector<IndexRow>& rows,
                       const BatchFacts& facts, const IndexOptions& options) {
  int ok = 0, skipped = 0, failed = 0, ran = 0;
  double work = 0.0;
  for (const IndexRow& row : rows) {
    ++(row.status == "ok" ? ok : row.status == "skipped" ? skipped : failed);
    if (row.status != "skipped" && row.seconds > 0.0) ++ran;
    work += row.seconds;
  }
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      << "<title>" << escape_markup(facts.title) << "</title>\n<style>\n"
      << export_detail::kPageStyle
      << "#parts th[data-key]{cursor:pointer;user-select:none}#parts "
         "th[aria-sort=ascending]::after{content:\" \\25B2\"}"
         "#parts th[aria-sort=descending]::after{content:\" \\25BC\"}\n"
         "#parts tr[data-href]{cursor:pointer}#parts tbody tr:hover{background:#f6f8fa}\n"
         "td.thumb{padding:2px 6px}td.thumb "
         "svg{display:block}td.name{min-width:13em;max-width:20em;overflow-wrap:break-word}\n"
         ".o{fill:#e3ebf5;stroke:#222;stroke-width:1.5;fill-rule:evenodd}.h{fill:none;stroke:#"
         "d01c1c;stroke-width:1.2}"
         ".u,.d{fill:none;stroke-width:1.2;stroke-dasharray:6 "
         "3}.u{stroke:#1a9850}.d{stroke:#2166ac}\n"
         ".counts span{margin-right:1em}#controls{margin:1em 0}#controls input{width:18em}\n"
         "dl.facts{display:grid;grid-template-columns:max-content auto;gap:.2em 1em;margin:.5em "
         "0}dl.facts dt{color:#57606a}"
         "dl.facts dd{margin:0}\n</style>\n</head>\n<body>\n";
  out << "<h1>" << escape_markup(facts.title) << "</h1>\n";
  // Skipped (up to date) is a batch's rerun; an assembly's page is of one run.
  out << "<p class=\"counts\"><strong>" << rows.size() << " parts:</strong> <span class=\"st ok\">"
      << ok << " ok</span>"
      << (facts.run_figures ? fmt::format("<span class=\"st skipped\">{} skipped</span>", skipped)
                            : std::string())
      << "<span class=\"st failed\">" << failed << " failed</span></p>\n<dl class=\"facts\">\n";
  if (facts.run_figures) {
    out << "<dt>elapsed</dt><dd id=\"elapsed\">" << duration(facts.elapsed_seconds)
        << (facts.runs > 1 ? fmt::format(" ({} runs, their times added)", facts.runs)
                           : std::string())
        << "</dd>\n";
    out << "<dt>parts per minute</dt><dd id=\"rate\">"
        << (facts.elapsed_seconds > 0.0 && ran > 0
                ? fmt::format("{:.1f}", ran * 60.0 / facts.elapsed_seconds)
                : "\u2014")
        << (ran > 0 ? fmt::format(" ({} parts run, {} of work)", ran, duration(work))
                    : std::string())
        << "</dd>\n";
    out << "<dt>options</dt><dd id=\"options\"><code>"
        << escape_markup(facts.options.empty() ? "defaults" : facts.options) << "</code></dd>\n";
  }
  out << "</dl>\n";
  out << "<div id=\"controls\" hidden><label>status <select id=\"status\"><option "
         "value=\"\">all</option>"
         "<option value=\"ok\">ok</option><option value=\"skipped\">skipped</option>"
         "<option value=\"failed\">failed</option></select></label> "
         "<label>find <input id=\"search\" type=\"search\" placeholder=\"part name or "
         "message\"></label></div>\n";
  // Forming columns only where a one-step blank needs them.
  const bool forming = std::any_of(rows.begin(), rows.end(), [](const IndexRow& row) {
    return row.thickening_max_percent || row.crack_percent || row.marginal_percent;
  });
  out << "<table id=\"parts\">\n<thead><tr><th>blank</th><th data-key=\"name\" "
         "data-type=\"text\">part</th>"
         "<th data-key=\"status\" data-type=\"text\">status</th>"
         "<th data-key=\"quantity\" class=\"n\">qty</th>"
         "<th data-key=\"thickness\" class=\"n\">t mm</th>"
         "<th data-key=\"material\" data-type=\"text\">material</th><th data-key=\"size\" "
         "class=\"n\">size mm</th>"
         "<th data-key=\"area\" class=\"n\">area mm\u00b2</th><th data-key=\"cut\" class=\"n\">cut "
         "mm</th>"
         "<th data-key=\"bends\" class=\"n\">bends</th><th data-key=\"strain_rms\" "
         "class=\"n\">strain rms %</th>"
         "<th data-key=\"strain_max\" class=\"n\">strain max %</th><th data-key=\"thinning\" "
         "class=\"n\">thinning %</th>"
      << (forming ? "<th data-key=\"thickening\" class=\"n\">thickening %</th>"
                    "<th data-key=\"crack\" class=\"n\">crack % area</th>"
                    "<th data-key=\"marginal\" class=\"n\">marginal % area</th>"
                  : "")
      << "<th data-key=\"warnings\" class=\"n\">warnings</th><th data-key=\"seconds\" "
         "class=\"n\">s</th></tr></thead>\n"
         "<tbody>\n";
  const auto number = [](std::optional<double> v, int decimals) {
    if (!v) return std::string("<td class=\"n\" data-v=\"\">\u2014</td>");
    return fmt::format("<td class=\"n\" data-v=\"{}\">{:.{}f}</td>", short_number(*v, 6), *v,
                       decimals);
  };
  const auto count = [&](std::optional<int> v) {
    return number(v ? std::optional<double>(*v) : std::nullopt, 0);
  };
  for (const IndexRow& row : rows) {
    const std::string status =
        row.status == "ok" || row.status == "skipped" ? row.status : "failed";
    const std::string href = row.link.empty() ? std::string() : escape_markup(url_path(row.link));
    out << "<tr class=\"part\" data-status=\"" << status << "\"";
    if (!href.empty()) out << " data-href=\"" << href << "\"";
    out << "><td class=\"thumb\">" << thumbnail_svg(row.sketch, options)
        << "</td><td class=\"name\">";
    // A long path breaks after a folder's slash, never inside a file name's extension.
    std::string name;
    for (const char c : escape_markup(row.name))
      name += c == '/' ? std::string("/<wbr>") : std::string(1, c);
    if (href.empty()) {
      out << name;
    } else {
      out << "<a href=\"" << href << "\">" << name << "</a>";
    }
    out << "</td><td data-v=\"" << status << "\"><span class=\"st " << status << "\">" << status
        << "</span>";
    if (!row.error.empty() || !row.code.empty()) {
      out << "<div class=\"reason\">";
      if (!row.code.empty()) out << "<code>" << escape_markup(row.code) << "</code> ";
      out << escape_markup(row.error) << "</div>";
    }
    out << "</td>" << count(row.quantity) << number(row.thickness_mm, 2) << "<td data-v=\""
        << escape_markup(row.material) << "\">" << escape_markup(row.material) << "</td>";
    if (row.width_mm && row.height_mm) {
      out << fmt::format("<td class=\"n\" data-v=\"{}\">{:.1f} \u00d7 {:.1f}</td>",
                         short_number(*row.width_mm * *row.height_mm, 3), *row.width_mm,
                         *row.height_mm);
    } else {
      out << number(std::nullopt, 0);
    }
    out << number(row.area_mm2, 1) << number(row.cut_length_mm, 1) << count(row.bends)
        << number(row.strain_rms_percent, 4) << number(row.strain_max_percent, 4)
        << number(row.thinning_max_percent, 4);
    if (forming)
      out << number(row.thickening_max_percent, 2) << number(row.crack_percent, 2)
          << number(row.marginal_percent, 2);
    out << count(row.warnings) << number(row.seconds, 1) << "</tr>\n";
  }
  out << "</tbody>\n</table>\n"
      << "<p class=\"muted\">Click a column's head to sort, a row to open the part's page. "
         "Thumbnails are simplified; "
         "the DXF is what to cut.</p>\n";
  if (!facts.totals.empty()) {
    out << "<h2>Per thickness</h2>\n<table id=\"totals\">\n<thead><tr><th class=\"n\">t "
           "mm</th><th class=\"n\">pieces</th><th class=\"n\">area mm\u00b2</th><th "
           "class=\"n\">mass kg</th></tr></thead>\n<tbody>\n";
    for (const ThicknessTotal& total : facts.totals) {
      out << "<tr>" << number(total.thickness_mm, 2) << count(total.pieces)
          << number(total.area_mm2, 1) << number(total.mass_kg, 3) << "</tr>\n";
    }
    out << "</tbody>\n</table>\n";
  }
  if (!facts.skipped.empty()) {
    out << "<h2>No blank</h2>\n<table id=\"skipped\">\n<thead><tr><th>body</th><th "
           "class=\"n\">qty</th><th>why</th></tr></thead>\n<tbody>\n";
    for (const CutListSkipped& body : facts.skipped) {
      out << "<tr><td>" << escape_markup(body.name) << "</td>" << count(body.quantity) << "<td>"
          << escape_markup(body.reason) << "</td></tr>\n";
    }
    out << "</tbody>\n</table>\n";
  }
  out << kIndexScript << "</body>\n</html>\n";
}

void write_batch_index(const fs::path& path, const std::vector<IndexRow>& rows,
                       const BatchFacts& facts, const IndexOptions& options) {
  write_file_atomically(path,
                        [&](std::ostream& out) { write_batch_index(out, rows, facts, options); });
}

}  // namespace blankflat
