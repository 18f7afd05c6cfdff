#include "export/svg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ostream>

#include "core/atomic_file.hpp"
#include "export/countersinks.hpp"
#include "export/forms.hpp"
#include "export/html.hpp"
#include "svg_head.hpp"

namespace blankflat {

using Eigen::Vector2d;
using export_detail::svg_line_width;
using export_detail::svg_number;
using export_detail::SvgFrame;

namespace {

std::vector<CountersinkMark> marks_of(const std::vector<Blank>& blanks) {
  std::vector<CountersinkMark> marks;
  for (const Blank& b : blanks)
    marks.insert(marks.end(), b.countersinks.begin(), b.countersinks.end());
  return marks;
}

std::string path_data(const Contour& c, const SvgFrame& f) {
  std::string d;
  const Vector2d p0 = f.map(c.points[0]);
  d += fmt::format("M {} {}", svg_number(p0.x()), svg_number(p0.y()));
  for (int i = 0; i < c.segment_count(); ++i) {
    const Vector2d q = f.map(c.end(i));
    if (c.bulges[i] == 0.0) {
      d += fmt::format(" L {} {}", svg_number(q.x()), svg_number(q.y()));
      continue;
    }
    const Arc arc = arc_from_bulge(c.start(i), c.end(i), c.bulges[i]);
    // Mirroring y turns counter-clockwise arcs into SVG's negative-angle direction: sweep 0.
    const int large = std::abs(c.bulges[i]) > 1.0 ? 1 : 0;
    const int sweep = c.bulges[i] > 0.0 ? 0 : 1;
    d += fmt::format(" A {0} {0} 0 {1} {2} {3} {4}", svg_number(arc.radius), large, sweep,
                     svg_number(q.x()), svg_number(q.y()));
  }
  if (c.closed) d += " Z";
  return d;
}

// The drawing's lines, one group per role in a colour and dash of its own; empty groups but the
// outline and the holes are left out.
void write_line_groups(std::ostream& out, const std::vector<Blank>& blanks, const SvgFrame& f,
                       const DrawingContent& content) {
  const bool centres = draws_centre_lines(content.bend_lines);
  const bool tangents = draws_tangent_lines(content.bend_lines);
  const double size = std::max((f.hi - f.lo).maxCoeff(), 1.0);
  const std::string dash = svg_number(size / 60.0), gap = svg_number(size / 200.0);
  struct Group {
    const char* id;
    const char* stroke;
    std::string extra;
  };
  const Group groups[] = {
      {"outline", "#000000", ""},
      {"holes", "#d01c1c", ""},
      {"face-lines", "#969696", ""},
      {"bend-tangents", "#7a7a7a", fmt::format(" stroke-dasharray=\"{} {}\"", dash, gap)},
      {"bends-up", "#1a9850", fmt::format(" stroke-dasharray=\"{0} {1} {1} {1}\"", dash, gap)},
      {"bends-down", "#2166ac", fmt::format(" stroke-dasharray=\"{0} {1} {1} {1}\"", dash, gap)},
      {"center-marks", "#b000b0", ""},
      {"countersinks", "#e08000", fmt::format(" stroke-dasharray=\"{} {}\"", gap, gap)},
      {"forms", "#c000c0", fmt::format(" stroke-dasharray=\"{} {}\"", gap, gap)}};
  const double width = svg_line_width((f.hi - f.lo).maxCoeff());
  for (int g = 0; g < 9; ++g) {
    std::string paths;
    auto write = [&](const std::string& d) { paths += "<path d=\"" + d + "\"/>\n"; };
    auto segment = [&](const Vector2d& a, const Vector2d& b) {
      const Vector2d p = f.map(a), q = f.map(b);
      write(fmt::format("M {} {} L {} {}", svg_number(p.x()), svg_number(p.y()), svg_number(q.x()),
                        svg_number(q.y())));
    };
    for (const Blank& b : blanks) {
      if (g == 0) write(path_data(b.outer, f));
      if (g == 1) {
        for (const Contour& c : b.holes) write(path_data(c, f));
      }
      for (const FaceLine& line : g == 2 || g == 3 ? b.face_lines : std::vector<FaceLine>{}) {
        const bool tangent = is_bend_tangent(b, line);
        if ((g == 2 && !tangent && content.face_lines) || (g == 3 && tangent && tangents))
          write(path_data(line.curve, f));
      }
      for (const BendLine& bend :
           (g == 4 || g == 5) && centres ? b.bend_lines : std::vector<BendLine>{}) {
        if (bend.up != (g == 4)) continue;
        for (const auto& [from, to] : drawn_pieces(bend)) segment(from, to);
      }
      for (const Contour& hole :
           g == 6 && content.center_marks ? b.holes : std::vector<Contour>{}) {
        if (!hole.is_circle) continue;
        const double arm = 0.5 * hole.radius;
        segment(hole.centre - Vector2d(arm, 0.0), hole.centre + Vector2d(arm, 0.0));
        segment(hole.centre - Vector2d(0.0, arm), hole.centre + Vector2d(0.0, arm));
      }
    }
    for (const CountersinkMark& mark : g == 7 ? marks_of(blanks) : std::vector<CountersinkMark>{})
      write(path_data(circle_contour(mark.centre, 0.5 * mark.diameter, true), f));
    for (const Blank& b : g == 8 ? blanks : std::vector<Blank>{}) {
      for (const FormMark& mark : b.forms) {
        for (const Contour& piece : mark.outline) write(path_data(piece, f));
      }
    }
    if (paths.empty() && g >= 2) continue;
    out << fmt::format("<g id=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\"{}>\n",
                       groups[g].id, groups[g].stroke, svg_number(width), groups[g].extra)
        << paths << "</g>\n";
  }
}

// The labels: each bend's (where it has room), each countersink's and each form's.
void write_labels(std::ostream& out, const std::vector<Blank>& blanks, const SvgFrame& f) {
  std::string labels;
  for (const Blank& b : blanks) {
    const auto places = place_bend_labels(b);
    for (size_t i = 0; i < b.bend_lines.size(); ++i) {
      const BendLine& bend = b.bend_lines[i];
      const auto& place = places[i];
      if (!place) continue;
      const Vector2d at = f.map(place->at);
      // SVG's y runs down, so a counter-clockwise turn in the blank is a negative rotation.
      labels += fmt::format(
          "<text x=\"{0}\" y=\"{1}\" font-size=\"{2}\" fill=\"{3}\" transform=\"rotate({4} {0} "
          "{1})\">{5}</text>\n",
          svg_number(at.x()), svg_number(at.y()), svg_number(place->height),
          bend.up ? "#1a9850" : "#2166ac", svg_number(-place->angle_deg),
          escape_markup(bend.label));
    }
  }
  if (!labels.empty()) {
    out << "<g id=\"bend-labels\" font-family=\"sans-serif\" text-anchor=\"middle\">\n"
        << labels << "</g>\n";
  }
  std::string notes;
  for (const CountersinkMark& mark : marks_of(blanks)) {
    const double height = countersink_label_height(mark), r = 0.5 * mark.diameter;
    const Vector2d at = f.map(mark.centre + Vector2d(r, r) + Vector2d::Constant(0.3 * height));
    notes += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{}\">{}</text>\n", svg_number(at.x()),
                         svg_number(at.y()), svg_number(height), escape_markup(mark.label));
  }
  if (!notes.empty()) {
    out << "<g id=\"countersink-labels\" font-family=\"sans-serif\" fill=\"#e08000\">\n"
        << notes << "</g>\n";
  }
  std::string forms;
  for (const Blank& b : blanks) {
    for (const FormMark& mark : b.forms) {
      const double height = form_label_height(mark);
      const Vector2d at = f.map(mark.centre - Vector2d(0.0, 0.5 * height));
      forms +=
          fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{}\">{}</text>\n", svg_number(at.x()),
                      svg_number(at.y()), svg_number(height), escape_markup(mark.label));
    }
  }
  if (!forms.empty()) {
    out << "<g id=\"form-labels\" font-family=\"sans-serif\" text-anchor=\"middle\" "
           "fill=\"#c000c0\">\n"
        << forms << "</g>\n";
  }
}

}  // namespace

void write_svg(std::ostream& out, const std::vector<Blank>& blanks, const SvgOptions& options) {
  SvgFrame f{Vector2d::Constant(INFINITY), Vector2d::Constant(-INFINITY), options.margin};
  for (const Blank& b : blanks) {
    const auto [lo, hi] = bounding_box(b.outer);
    f.lo = f.lo.cwiseMin(lo);
    f.hi = f.hi.cwiseMax(hi);
  }
  if (blanks.empty()) f.lo = f.hi = Vector2d::Zero();
  export_detail::open_svg(out, f.width(), f.height(), options.title);
  write_line_groups(out, blanks, f, options.content);
  if (options.content.bend_labels) write_labels(out, blanks, f);
  out << "</svg>\n";
}

void write_svg(const std::filesystem::path& path, const std::vector<Blank>& blanks,
               const SvgOptions& options) {
  write_file_atomically(path, [&](std::ostream& out) { write_svg(out, blanks, options); });
}

namespace export_detail {

std::string svg_number(double v) { return fmt::format("{:.6f}", v == 0.0 ? 0.0 : v); }

double svg_line_width(double size) {
  return std::min(std::clamp(size / 1000.0, 0.2, 1.0), size / 100.0);
}

void open_svg(std::ostream& out, double width, double height, const std::string& title,
              const std::string& attributes) {
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{0}mm\" height=\"{1}mm\" "
      "viewBox=\"0 0 {0} {1}\"{2}>\n",
      svg_number(width), svg_number(height), attributes.empty() ? "" : " " + attributes);
  if (!title.empty()) out << "<title>" << escape_markup(title) << "</title>\n";
}

}  // namespace export_detail

}  // namespace blankflat
