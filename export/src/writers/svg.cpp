#include "export/svg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <ostream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/geometry.hpp"
#include "export/countersinks.hpp"
#include "export/forms.hpp"
#include "export/html.hpp"
#include "svg_head.hpp"

namespace blankflat {

using Eigen::Vector2d;
using UV = VertexUV;

namespace {

std::vector<CountersinkMark> marks_of(const std::vector<Blank>& blanks) {
  std::vector<CountersinkMark> marks;
  for (const Blank& b : blanks)
    marks.insert(marks.end(), b.countersinks.begin(), b.countersinks.end());
  return marks;
}

// Flat millimetres (y up) to SVG user units (y down), the box's top-left corner at the margin.
struct Frame {
  Vector2d lo, hi;
  double margin;
  double width() const { return hi.x() - lo.x() + 2.0 * margin; }
  double height() const { return hi.y() - lo.y() + 2.0 * margin; }
  Vector2d map(const Vector2d& p) const {
    return {p.x() - lo.x() + margin, hi.y() - p.y() + margin};
  }
};

std::string num(double v) { return fmt::format("{:.6f}", v == 0.0 ? 0.0 : v); }

std::string path_data(const Contour& c, const Frame& f) {
  std::string d;
  const Vector2d p0 = f.map(c.points[0]);
  d += fmt::format("M {} {}", num(p0.x()), num(p0.y()));
  for (int i = 0; i < c.segment_count(); ++i) {
    const Vector2d q = f.map(c.end(i));
    if (c.bulges[i] == 0.0) {
      d += fmt::format(" L {} {}", num(q.x()), num(q.y()));
      continue;
    }
    const Arc arc = arc_from_bulge(c.start(i), c.end(i), c.bulges[i]);
    // Mirroring y turns counter-clockwise arcs into SVG's negative-angle direction: sweep 0.
    const int large = std::abs(c.bulges[i]) > 1.0 ? 1 : 0;
    const int sweep = c.bulges[i] > 0.0 ? 0 : 1;
    d += fmt::format(" A {0} {0} 0 {1} {2} {3} {4}", num(arc.radius), large, sweep, num(q.x()),
                     num(q.y()));
  }
  if (c.closed) d += " Z";
  return d;
}

std::string hex(const Eigen::Vector3d& rgb) {
  const auto c = [](double v) {
    return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
  };
  return fmt::format("#{:02x}{:02x}{:02x}", c(rgb.x()), c(rgb.y()), c(rgb.z()));
}

// Colour at t in [0, 1] on a ramp through evenly spaced anchor colours.
template <size_t N>
Eigen::Vector3d ramp(const std::array<Eigen::Vector3d, N>& anchors, double t) {
  const double x = std::clamp(t, 0.0, 1.0) * (N - 1);
  const size_t i = std::min(static_cast<size_t>(x), N - 2);
  return anchors[i] + (x - static_cast<double>(i)) * (anchors[i + 1] - anchors[i]);
}

Eigen::Vector3d rgb(int hexcode) {
  return Eigen::Vector3d((hexcode >> 16) & 0xff, (hexcode >> 8) & 0xff, hexcode & 0xff) / 255.0;
}

// Stroke width in mm for a drawing whose larger side is `size` mm. A thousandth of it shows as
// about a pixel when the picture is fitted to a screen; at least 0.2 mm (0.75 px at 96 dpi at
// true size) and at most 1 mm, so small holes stay open, but never more than a hundredth of
// the drawing. A width in mm, not a non-scaling one: Chromium reads a non-scaling stroke's
// width in screen pixels, librsvg in user units (mm).
double line_width(double size) {
  return std::min(std::clamp(size / 1000.0, 0.2, 1.0), size / 100.0);
}

// Micrometres as mm in the shortest SVG form: "12.5", ".25", "-.005", "3".
std::string microns(std::int64_t um) {
  std::string out = um < 0 ? "-" : "";
  const std::int64_t a = um < 0 ? -um : um;
  if (a >= 1000) out += std::to_string(a / 1000);
  if (a % 1000 != 0) {
    std::string fraction = fmt::format("{:03d}", a % 1000);
    fraction.erase(fraction.find_last_not_of('0') + 1);
    out += "." + fraction;
  } else if (a < 1000) {
    out += "0";
  }
  return out;
}

// Appends a number to path data, with a space only where the grammar needs one.
void append_number(std::string& d, std::int64_t um) {
  const std::string n = microns(um);
  if (!d.empty() && n[0] != '-' &&
      (std::isdigit(static_cast<unsigned char>(d.back())) || d.back() == '.'))
    d += ' ';
  d += n;
}

// Area-weighted 99th percentile of `magnitude`: the smallest value that 99 % of the area is
// not above. Infinite values take part as the largest.
double percentile99(const std::vector<double>& magnitude, const std::vector<double>& area) {
  std::vector<size_t> order(magnitude.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return magnitude[a] < magnitude[b]; });
  const double total = std::accumulate(area.begin(), area.end(), 0.0);
  double below = 0.0;
  for (size_t i : order) {
    below += area[i];
    if (below >= 0.99 * total) return magnitude[i];
  }
  return 0.0;
}

// Scale labels: three significant digits, but whole numbers from 1000 to a million
// ("512340", not "5.12e+05").
std::string percent(double v) {
  if (v == 0.0) return "0";
  if (std::abs(v) >= 1000.0 && std::abs(v) < 1e6) return fmt::format("{:.0f}", v);
  return fmt::format("{:.3g}", v);
}

}  // namespace

namespace {

// The drawing's lines, one group per role in a colour and dash of its own; empty groups but the
// outline and the holes are left out.
void write_line_groups(std::ostream& out, const std::vector<Blank>& blanks, const Frame& f,
                       const DrawingContent& content) {
  const bool centres = draws_centre_lines(content.bend_lines);
  const bool tangents = draws_tangent_lines(content.bend_lines);
  const double size = std::max((f.hi - f.lo).maxCoeff(), 1.0);
  const std::string dash = num(size / 60.0), gap = num(size / 200.0);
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
  const double width = line_width((f.hi - f.lo).maxCoeff());
  for (int g = 0; g < 9; ++g) {
    std::string paths;
    auto write = [&](const std::string& d) { paths += "<path d=\"" + d + "\"/>\n"; };
    auto segment = [&](const Vector2d& a, const Vector2d& b) {
      const Vector2d p = f.map(a), q = f.map(b);
      write(fmt::format("M {} {} L {} {}", num(p.x()), num(p.y()), num(q.x()), num(q.y())));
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
                       groups[g].id, groups[g].stroke, num(width), groups[g].extra)
        << paths << "</g>\n";
  }
}

// The labels: each bend's (where it has room), each countersink's and each form's.
void write_labels(std::ostream& out, const std::vector<Blank>& blanks, const Frame& f) {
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
          num(at.x()), num(at.y()), num(place->height), bend.up ? "#1a9850" : "#2166ac",
          num(-place->angle_deg), escape_markup(bend.label));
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
    notes += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{}\">{}</text>\n", num(at.x()),
                         num(at.y()), num(height), escape_markup(mark.label));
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
      forms += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{}\">{}</text>\n", num(at.x()),
                           num(at.y()), num(height), escape_markup(mark.label));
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
  Frame f{Vector2d::Constant(INFINITY), Vector2d::Constant(-INFINITY), options.margin};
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

namespace {

Vector2d flat_corner(const TriMesh& mesh, const UV& uv, int t, int k) {
  return uv.row(mesh.F(t, k)).transpose();
}

// The triangles the map colours, each with its value in percent, that value's magnitude and its
// flat area; and the largest and smallest value.
struct StrainSamples {
  std::vector<int> tris;
  std::vector<double> value, magnitude, area;
  double largest = -INFINITY, smallest = INFINITY;
};

StrainSamples strain_samples(const TriMesh& mesh, const UV& uv, const Distortion& distortion,
                             bool thinning) {
  StrainSamples s;
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    const double e1 = distortion.eps1(t);
    const double e2 = distortion.eps2(t);
    if (std::isnan(e1) || std::isnan(e2)) continue;  // filler triangles carry no strain
    const double v = 100.0 * (thinning ? e1 + e2 : std::max(std::abs(e1), std::abs(e2)));
    s.tris.push_back(t);
    s.value.push_back(v);
    s.magnitude.push_back(std::abs(v));
    const Vector2d a = flat_corner(mesh, uv, t, 0), b = flat_corner(mesh, uv, t, 1),
                   c = flat_corner(mesh, uv, t, 2);
    s.area.push_back(0.5 * std::abs(orient2d(a, b, c)));
    s.largest = std::max(s.largest, v);
    s.smallest = std::min(s.smallest, v);
  }
  return s;
}

// The colour scale: up to `top` percent in kStrainColourBands bands (thinning from -top).
struct StrainScale {
  bool thinning;
  double top;

  // Sequential ramp for strain magnitude (viridis anchors), diverging blue-white-red for
  // thinning: thickening blue, thinning red. Each band takes one colour, the bottom band the
  // ramp's first and the top band its last.
  std::string colour(int band) const {
    const std::array<Eigen::Vector3d, 5> sequential = {rgb(0x440154), rgb(0x3b528b), rgb(0x21918c),
                                                       rgb(0x5ec962), rgb(0xfde725)};
    const std::array<Eigen::Vector3d, 3> diverging = {rgb(0x2166ac), rgb(0xf7f7f7), rgb(0xb2182b)};
    const double t = band / (kStrainColourBands - 1.0);
    return hex(thinning ? ramp(diverging, t) : ramp(sequential, t));
  }

  // Values beyond the scale (and infinite ones) take the end bands; written so NaN cannot
  // reach the integer conversion.
  int band_of(double v) const {
    const double t = thinning ? 0.5 + 0.5 * v / top : v / top;
    return t >= 1.0  ? kStrainColourBands - 1
           : t > 0.0 ? static_cast<int>(t * kStrainColourBands)
                     : 0;
  }
};

// The sizes of the picture beside the map's frame: its font, the legend's bar and width, the
// room under the bar, and the picture's height.
struct StrainLegendSize {
  double size, font, bar, legend, below_bar, height;
};

StrainLegendSize strain_legend_size(const Frame& f, double margin, bool thinning) {
  StrainLegendSize s;
  s.size = std::max({f.hi.x() - f.lo.x(), f.hi.y() - f.lo.y(), 1.0});
  s.font = s.size / 30.0;
  s.bar = s.size / 25.0;
  const int notes = thinning ? 2 : 1;  // "max" (and "min") lines under the bar
  s.legend = s.bar + 10.0 * s.font;    // bar, then tick labels like "≤ -0.0075 %"
  s.below_bar = (0.6 + 1.3 * notes) * s.font;
  // Room for the legend (title, a bar of 6 font sizes, the notes) on flat strips.
  s.height = std::max(f.height(), 2.0 * margin + 8.2 * s.font + s.below_bar);
  return s;
}

// Each band's outline: the edges of its triangles with every edge two of them share cancelled,
// as (from, to) vertex pairs with their count. Each triangle is taken counter-clockwise, so the
// region's winding is the number of its triangles over a point and the nonzero fill paints
// exactly them, even where a flipped triangle overlaps.
using BandEdges = std::map<std::pair<int, int>, int>;

std::vector<BandEdges> band_outlines(const TriMesh& mesh, const UV& uv, const StrainSamples& s,
                                     const StrainScale& scale) {
  std::vector<BandEdges> edges(kStrainColourBands);
  for (size_t i = 0; i < s.tris.size(); ++i) {
    const int t = s.tris[i];
    std::array<int, 3> v = {mesh.F(t, 0), mesh.F(t, 1), mesh.F(t, 2)};
    if (orient2d(flat_corner(mesh, uv, t, 0), flat_corner(mesh, uv, t, 1),
                 flat_corner(mesh, uv, t, 2)) < 0.0)
      std::swap(v[1], v[2]);
    auto& band = edges[scale.band_of(s.value[i])];
    for (int k = 0; k < 3; ++k) {
      const std::pair<int, int> e(v[k], v[(k + 1) % 3]);
      const auto twin = band.find({e.second, e.first});
      if (twin == band.end()) {
        ++band[e];
      } else if (--twin->second == 0) {
        band.erase(twin);
      }
    }
  }
  return edges;
}

// A band's outline as path data, corners on a micrometre grid so shared corners stay shared.
// Every corner has as many edges in as out, so a walk from any corner comes back to it.
// Relative moves and lines throughout (after "z" the pen is back at the loop's start).
std::string outline_path(const BandEdges& edges, const Frame& f, const UV& uv) {
  const auto grid = [&](int vertex) -> std::array<std::int64_t, 2> {
    const Vector2d p = f.map(uv.row(vertex).transpose());
    return {std::llround(1000.0 * p.x()), std::llround(1000.0 * p.y())};
  };
  std::map<int, std::vector<int>> next;
  for (const auto& [e, count] : edges) next[e.first].insert(next[e.first].end(), count, e.second);
  std::string d;
  std::array<std::int64_t, 2> pen = {0, 0};
  for (auto& [start, outgoing] : next) {
    while (!outgoing.empty()) {
      std::array<std::int64_t, 2> at = grid(start);
      const bool first = d.empty();
      d += first ? 'M' : 'm';
      append_number(d, at[0] - pen[0]);
      append_number(d, at[1] - pen[1]);
      pen = at;
      if (first) d += 'l';  // pairs after M are absolute lines, after m relative ones
      for (int v = start;;) {
        auto& from = next[v];
        v = from.back();
        from.pop_back();
        if (v == start) break;
        const std::array<std::int64_t, 2> q = grid(v);
        append_number(d, q[0] - at[0]);
        append_number(d, q[1] - at[1]);
        at = q;
      }
      d += 'z';
    }
  }
  return d;
}

// Legend: its name, then a vertical bar from the bottom of the scale up to its top in the
// map's bands, five labels, and the extreme values under it.
void write_strain_legend(std::ostream& out, const Frame& f, const StrainLegendSize& size,
                         const StrainScale& scale, const StrainSamples& s, double stroke) {
  const double font = size.font, bar = size.bar, top = scale.top, margin = f.margin;
  const bool thinning = scale.thinning;
  const bool above = s.largest > top;
  const bool below = thinning && s.smallest < -top;
  const double x0 = f.width() + font;
  const double y_top = margin + 2.2 * font;
  const double y_bottom = size.height - margin - size.below_bar;
  const double lo = thinning ? -top : 0.0;
  out << "<defs><linearGradient id=\"scale\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">\n";
  for (int b = 0; b < kStrainColourBands; ++b) {
    for (const int edge : {b, b + 1}) {
      out << fmt::format("<stop offset=\"{}\" stop-color=\"{}\"/>\n",
                         num(static_cast<double>(edge) / kStrainColourBands), scale.colour(b));
    }
  }
  out << "</linearGradient></defs>\n";
  out << fmt::format("<g id=\"legend\" font-family=\"sans-serif\" font-size=\"{}\">\n", num(font));
  out << fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"url(#scale)\" stroke=\"#000\" "
      "stroke-width=\"{}\"/>\n",
      num(x0), num(y_top), num(bar), num(y_bottom - y_top), num(stroke));
  // Labels centred on their heights by a baseline half a cap height lower: librsvg ignores
  // dominant-baseline, Chromium honours it.
  const auto text = [&](double x, double y, const std::string& what) {
    out << fmt::format("<text x=\"{}\" y=\"{}\">{}</text>\n", num(x), num(y), what);
  };
  for (int k = 0; k <= 4; ++k) {
    const double v = lo + (top - lo) * k / 4.0;
    const double y = y_bottom - (y_bottom - y_top) * k / 4.0;
    const char* clip = k == 4 && above ? "\u2265 " : k == 0 && below ? "\u2264 " : "";
    text(x0 + bar + 0.5 * font, y + 0.36 * font, fmt::format("{}{} %", clip, percent(v)));
  }
  text(x0, margin + font, thinning ? "thinning" : "strain");
  if (!s.tris.empty()) {
    text(x0, y_bottom + 1.6 * font, fmt::format("max {} %", percent(s.largest)));
    if (thinning) text(x0, y_bottom + 2.9 * font, fmt::format("min {} %", percent(s.smallest)));
  }
  out << "</g>\n";
}

}  // namespace

void write_strain_svg(std::ostream& out, const TriMesh& mesh, const UV& uv,
                      const Distortion& distortion, const StrainMapOptions& options) {
  if (uv.rows() != mesh.V.rows()) {
    throw Error(fmt::format("the flat positions have {} rows but the mesh has {} vertices",
                            uv.rows(), mesh.V.rows()));
  }
  if (distortion.eps1.size() != mesh.F.rows() || distortion.eps2.size() != mesh.F.rows()) {
    throw Error(
        "the strain map needs the principal strains of every triangle; measure the distortion of "
        "this mesh first");
  }
  const bool thinning = options.quantity == StrainQuantity::thinning;
  const StrainSamples samples = strain_samples(mesh, uv, distortion, thinning);
  // An automatic scale tops where 99 % of the area is below, so a few wild slivers do not turn
  // the rest into one colour; and at least at the floor, so an exact development (strains of
  // solver noise) shows as no strain at all, not as noise stretched over the whole scale.
  const double top =
      options.scale_percent > 0.0
          ? options.scale_percent
          : std::max(percentile99(samples.magnitude, samples.area), kSmallestStrainScalePercent);
  const StrainScale scale{thinning, top};

  Frame f{Vector2d::Constant(INFINITY), Vector2d::Constant(-INFINITY), options.margin};
  for (int t : samples.tris) {
    for (int k = 0; k < 3; ++k) {
      f.lo = f.lo.cwiseMin(flat_corner(mesh, uv, t, k));
      f.hi = f.hi.cwiseMax(flat_corner(mesh, uv, t, k));
    }
  }
  if (samples.tris.empty()) f.lo = f.hi = Vector2d::Zero();
  const StrainLegendSize size = strain_legend_size(f, options.margin, thinning);
  export_detail::open_svg(out, f.width() + size.legend, size.height, options.title);

  // One path per band; a same-colour stroke on each band's outline covers the anti-aliasing
  // seams between bands.
  const std::vector<BandEdges> edges = band_outlines(mesh, uv, samples, scale);
  const double stroke = line_width(size.size);
  out << fmt::format("<g id=\"strain\" stroke-width=\"{}\" stroke-linejoin=\"round\">\n",
                     num(stroke));
  for (int b = 0; b < kStrainColourBands; ++b) {
    if (edges[b].empty()) continue;
    out << fmt::format("<path fill=\"{0}\" stroke=\"{0}\" d=\"{1}\"/>\n", scale.colour(b),
                       outline_path(edges[b], f, uv));
  }
  out << "</g>\n";
  write_strain_legend(out, f, size, scale, samples, stroke);
  out << "</svg>\n";
}

void write_strain_svg(const std::filesystem::path& path, const TriMesh& mesh, const UV& uv,
                      const Distortion& distortion, const StrainMapOptions& options) {
  write_file_atomically(
      path, [&](std::ostream& out) { write_strain_svg(out, mesh, uv, distortion, options); });
}

namespace export_detail {

void open_svg(std::ostream& out, double width, double height, const std::string& title,
              const std::string& attributes) {
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{0}mm\" height=\"{1}mm\" "
      "viewBox=\"0 0 {0} {1}\"{2}>\n",
      num(width), num(height), attributes.empty() ? "" : " " + attributes);
  if (!title.empty()) out << "<title>" << escape_markup(title) << "</title>\n";
}

}  // namespace export_detail

}  // namespace blankflat
