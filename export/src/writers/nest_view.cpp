#include "export/nest_view.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <ostream>

#include "core/atomic_file.hpp"
#include "export/html.hpp"
#include "page_style.hpp"
#include "svg_head.hpp"

namespace blankflat {

using Eigen::Vector2d;

namespace {

std::string num(double v) { return fmt::format("{:.2f}", v == 0.0 ? 0.0 : v); }

// The sheets' layout in the picture: each sheet's top edge, from the picture's top.
struct Layout {
  double width = 0.0, height = 0.0, gap = 0.0, caption = 0.0;
  std::vector<double> top;
};

Layout layout_of(const NestViewGroup& group) {
  Layout l;
  for (const NestViewSheet& s : group.sheets) l.width = std::max(l.width, s.length);
  l.width = std::max(l.width, 1.0);
  l.caption = 0.025 * l.width;
  l.gap = 2.5 * l.caption;
  l.height = 0.0;
  for (const NestViewSheet& s : group.sheets) {
    l.height += l.gap;
    l.top.push_back(l.height);
    l.height += s.width;
  }
  l.height += 0.5 * l.gap;
  return l;
}

std::string path_of(const NestViewPart& part, double top, double width, double least) {
  std::string d;
  for (const auto& ring : part.rings) {
    Vector2d last(INFINITY, INFINITY);
    bool first = true;
    for (size_t k = 0; k < ring.size(); ++k) {
      const Vector2d& p = ring[k];
      if (!first && (p - last).norm() < least && k + 1 < ring.size()) continue;
      d += fmt::format("{}{} {} ", first ? "M" : "L", num(p.x()), num(top + width - p.y()));
      first = false;
      last = p;
    }
    d += "Z ";
  }
  return d;
}

void svg_body(std::ostream& out, const NestViewGroup& group, const Layout& l) {
  const double least = l.width / 2000.0;
  const double stroke = l.width / 1500.0;
  for (size_t i = 0; i < group.sheets.size(); ++i) {
    const NestViewSheet& s = group.sheets[i];
    const double top = l.top[i];
    out << fmt::format(
        "<text x=\"0\" y=\"{}\" font-size=\"{}\" font-family=\"sans-serif\">{} \u2014 {} x {} mm, "
        "{:.1f} %</text>\n",
        num(top - 0.6 * l.caption), num(l.caption), escape_markup(s.file), num(s.length),
        num(s.width), 100.0 * s.utilisation);
    out << fmt::format(
        "<rect x=\"0\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#f4f4f4\" stroke=\"#888\" "
        "stroke-width=\"{}\"/>\n",
        num(top), num(s.length), num(s.width), num(stroke));
    out << fmt::format(
        "<g fill=\"#e3ebf5\" fill-rule=\"evenodd\" stroke=\"#000\" stroke-width=\"{}\">\n",
        num(stroke));
    for (const NestViewPart& part : s.parts)
      out << "<path d=\"" << path_of(part, top, s.width, least) << "\"/>\n";
    out << "</g>\n<g font-family=\"sans-serif\" text-anchor=\"middle\" fill=\"#333\">\n";
    for (const NestViewPart& part : s.parts)
      if (part.label_height > 0)
        out << fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{}\">{}</text>\n",
                           num(part.label_at.x()),
                           num(top + s.width - part.label_at.y() + 0.35 * part.label_height),
                           num(part.label_height), escape_markup(part.name));
    out << "</g>\n";
  }
}

std::string percent(double part, double whole) {
  return whole > 0 ? fmt::format("{:.1f} %", 100.0 * part / whole) : "-";
}

}  // namespace

void write_nest_svg(std::ostream& out, const NestViewGroup& group) {
  const Layout l = layout_of(group);
  export_detail::open_svg(out, l.width, l.height, group.title);
  svg_body(out, group, l);
  out << "</svg>\n";
}

void write_nest_svg(const std::filesystem::path& path, const NestViewGroup& group) {
  write_file_atomically(path, [&](std::ostream& out) { write_nest_svg(out, group); });
}

void write_nest_page(std::ostream& out, const std::vector<NestViewGroup>& groups,
                     const std::vector<std::string>& warnings) {
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      << "<title>Nest \u2014 blankflat</title>\n<style>\n"
      << export_detail::kPageStyle
      << ".sheets svg{display:block;max-width:100%;height:auto;margin:.5em 0}\n</style>\n"
         "</head>\n<body>\n<h1>Nest</h1>\n";
  out << "<h2>Bill of sheets</h2>\n<table>\n<tr><th>group</th><th class=\"n\">sheets</th>"
         "<th>size, mm</th><th class=\"n\">copies</th><th class=\"n\">not nested</th>"
         "<th class=\"n\">utilisation</th></tr>\n";
  for (const NestViewGroup& g : groups) {
    std::map<std::pair<double, double>, int> bill;
    for (const NestViewSheet& s : g.sheets) ++bill[{s.length, s.width}];
    std::string sizes;
    for (const auto& [size, count] : bill)
      sizes += fmt::format("{}{} x {} x {}", sizes.empty() ? "" : ", ", count, num(size.first),
                           num(size.second));
    out << fmt::format(
        "<tr><td>{}</td><td class=\"n\">{}</td><td>{}</td><td class=\"n\">{}</td>"
        "<td class=\"n\">{}</td><td class=\"n\">{}</td></tr>\n",
        escape_markup(g.title), g.sheets.size(), sizes, g.copies, g.unplaced,
        percent(g.part_area, g.sheet_area));
  }
  out << "</table>\n";
  for (const NestViewGroup& g : groups) {
    out << "<h2>" << escape_markup(g.title) << "</h2>\n<ul>\n";
    for (const NestViewSheet& s : g.sheets)
      out << fmt::format(
          "<li><a href=\"{0}\">{0}</a>: {1} x {2} mm, {3} parts, {4:.1f} %, used to {5} mm</li>\n",
          escape_markup(s.file), num(s.length), num(s.width), s.parts.size(), 100.0 * s.utilisation,
          num(s.used_length));
    out << "</ul>\n<div class=\"sheets\">\n";
    const Layout l = layout_of(g);
    out << fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {} {}\">\n",
                       num(l.width), num(l.height));
    svg_body(out, g, l);
    out << "</svg>\n</div>\n";
  }
  if (!warnings.empty()) {
    out << "<h2>Warnings</h2>\n<ul>\n";
    for (const std::string& w : warnings) out << "<li>" << escape_markup(w) << "</li>\n";
    out << "</ul>\n";
  }
  out << "</body>\n</html>\n";
}

void write_nest_page(const std::filesystem::path& path, const std::vector<NestViewGroup>& groups,
                     const std::vector<std::string>& warnings) {
  write_file_atomically(path, [&](std::ostream& out) { write_nest_page(out, groups, warnings); });
}

}  // namespace blankflat
