// The part page: one part's drawing, strain map, bends, cut list, warnings and files.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <ostream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "export/html.hpp"
#include "forming/limits.hpp"
#include "html_text.hpp"
#include "page_style.hpp"

namespace blankflat {

namespace fs = std::filesystem;
using Eigen::Vector2d;
using nlohmann::json;
using Polyline = std::vector<Vector2d>;
using namespace export_detail;

namespace {

// A round length for a scale bar: 1, 2 or 5 times a power of ten, not above `most`.
double round_length(double most) {
  const double power = std::pow(10.0, std::floor(std::log10(most)));
  for (const double step : {5.0, 2.0, 1.0}) {
    if (step * power <= most) return step * power;
  }
  return power;
}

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

// One row of a figures table: a label and its value (HTML already).
void row(std::ostream& out, const std::string& label, const std::string& value) {
  out << "<tr><th>" << label << "</th><td class=\"n\">" << value << "</td></tr>\n";
}

// The page's head and title, up to its body's heading and the input's path.
void write_head(std::ostream& out, const std::string& name, const std::string& input) {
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
}

// The key figures: size, area, cut length, thickness, bends, strain and the time taken.
void write_figures(std::ostream& out, const json& report) {
  const auto box_side = [&](int i) -> std::optional<double> {
    if (!report.contains("blank") || !report["blank"].contains("bbox_mm")) return std::nullopt;
    const json& box = report["blank"]["bbox_mm"];
    return box.is_array() && box.size() == 2 && box[i].is_number()
               ? std::optional(box[i].get<double>())
               : std::nullopt;
  };
  out << "<table id=\"figures\">\n";
  row(out, "blank size", fixed(box_side(0), 2) + " \u00d7 " + fixed(box_side(1), 2) + " mm");
  const json min_rect =
      report.contains("blank") ? report["blank"].value("min_rect_mm", json()) : json();
  if (min_rect.is_array() && min_rect.size() == 2 && min_rect[0].is_number() &&
      min_rect[1].is_number()) {
    row(out, "smallest sheet",
        fixed(min_rect[0].get<double>(), 2) + " \u00d7 " + fixed(min_rect[1].get<double>(), 2) +
            " mm");
  }
  row(out, "area", fixed(number_at(report, {"blank", "area_mm2"}), 1, " mm\u00b2"));
  row(out, "cut length", fixed(number_at(report, {"blank", "cut_length_mm"}), 1, " mm"));
  row(out, "thickness", fixed(number_at(report, {"sheet", "thickness_mm"}), 3, " mm"));
  row(out, "bends", fixed(number_at(report, {"blank", "bend_count"}), 0));
  // A drawn blank's strain is the forming's, by design; its thinning is in the forming table
  // (the flat pattern's own "thinning" would name the wall's thickening so).
  const bool formed = report.contains("forming");
  row(out, formed ? "forming strain rms / max" : "strain rms / max",
      fixed(number_at(report, {"distortion", "strain_rms_percent"}), 4) + " / " +
          fixed(number_at(report, {"distortion", "strain_max_percent"}), 4, " %"));
  if (!formed) {
    row(out, "thinning max",
        fixed(number_at(report, {"distortion", "thinning_max_percent"}), 4, " %"));
    row(out, "area change",
        fixed(number_at(report, {"distortion", "area_change_percent"}), 4, " %"));
  }
  if (report.contains("timings") && report["timings"].is_object()) {
    double total = 0.0;
    for (const auto& [key, value] : report["timings"].items())
      total += value.is_number() ? value.get<double>() : 0.0;
    row(out, "time", fmt::format("{:.2f} s", total));
  }
  out << "</table>\n";
}

// The blank's drawing from the sketch, or where to find it.
void write_blank(std::ostream& out, const Sketch& sketch, const PartFiles& files,
                 const PartPageOptions& options) {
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
}

// The strain map, inline when small enough, else linked.
void write_strain(std::ostream& out, const std::string& strain_svg, const PartFiles& files,
                  const PartPageOptions& options) {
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
}

// A one-step blank's forming figures, its forming limit diagram beside them when written.
void write_forming(std::ostream& out, const json& report, const PartFiles& files) {
  const json& forming = report["forming"];
  const auto figure = [&](const char* key, int digits, const char* unit) {
    return fixed(number_at(report, {"forming", key}), digits, unit);
  };
  out << "<h2>Forming</h2>\n<table id=\"forming\">\n";
  row(out, "material", escape_markup(text_at(forming, "material")));
  row(out, "thickness before forming", figure("thickness_mm", 3, " mm"));
  row(out, "thickness min / max",
      figure("thickness_min_mm", 3, "") + " / " + figure("thickness_max_mm", 3, " mm"));
  row(out, "thinning max / thickening max",
      figure("thinning_max_percent", 1, "") + " / " + figure("thickening_max_percent", 1, " %"));
  row(out, "major strain max (minor there)",
      figure("major_strain_max", 3, "") + " (" + figure("minor_strain_at_major_max", 3, "") + ")");
  row(out, "FLC0 (engineering)", figure("flc0_percent", 1, " %"));
  row(out, "draw-in restraint", figure("restraint_n_per_mm", 0, " N/mm"));
  for (int z = 0; z < kFormingZoneCount; ++z) {
    const std::string zone(zone_name(static_cast<FormingZone>(z)));
    std::string label = "zone: " + zone;
    std::replace(label.begin(), label.end(), '_', ' ');
    std::optional<double> share = number_at(report, {"forming", "zones", zone.c_str()});
    if (share) *share *= 100.0;
    row(out, label, fixed(share, 1, " % of the area"));
  }
  out << "</table>\n";
  if (!files.fld_svg.empty())
    out << "<p><img class=\"fld\" src=\"" << escape_markup(url_path(files.fld_svg))
        << "\" alt=\"the forming limit diagram\"></p>\n";
  if (!files.zones_svg.empty())
    out << "<p><img class=\"fld\" src=\"" << escape_markup(url_path(files.zones_svg))
        << "\" alt=\"the part coloured by forming zone\"></p>\n";
}

// The bend table, numbered from 0 as the report's bends and the sketch number them.
void write_bends(std::ostream& out, const json& report) {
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
    int index = 0;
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
}

// The cut list in the order a shop reads it, then any key a newer report adds.
void write_cut_list(std::ostream& out, const json& report) {
  out << "<h2>Cut list</h2>\n<table id=\"cut-list\">\n";
  const json cut = report.value("cut_list", json::object());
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
}

// Every warning in full.
void write_warnings(std::ostream& out, const json& report) {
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
}

// Links to the files that exist, and the page's end.
void write_files(std::ostream& out, const PartFiles& files) {
  out << "<h2>Files</h2>\n<ul id=\"files\">\n";
  for (const PartOutput& output : kPartOutputs) {
    const std::string& file = files.*output.file;
    if (file.empty() || *output.label == '\0') continue;
    out << "<li><a href=\"" << escape_markup(url_path(file)) << "\">" << escape_markup(file)
        << "</a> " << output.label << "</li>\n";
  }
  out << "</ul>\n</body>\n</html>\n";
}

}  // namespace

void write_part_page(std::ostream& out, const json& report, const PartFiles& files,
                     const std::string& strain_svg, const PartPageOptions& options) {
  const std::string input = text_at(report, "input");
  const std::string name = input.empty() ? "part" : fs::path(input).filename().string();
  const Sketch sketch = sketch_of_report(report);
  write_head(out, name, input);
  write_figures(out, report);
  write_blank(out, sketch, files, options);
  write_strain(out, strain_svg, files, options);
  if (report.contains("forming") && report["forming"].is_object())
    write_forming(out, report, files);
  write_bends(out, report);
  write_cut_list(out, report);
  write_warnings(out, report);
  write_files(out, files);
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

}  // namespace blankflat
