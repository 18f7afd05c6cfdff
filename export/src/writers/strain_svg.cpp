// The strain map: a flat pattern's triangles coloured by their strain or thinning in bands, each
// band one path, beside its scale.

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
#include "export/svg.hpp"
#include "svg_head.hpp"

namespace blankflat {

using Eigen::Vector2d;
using UV = VertexUV;
using export_detail::svg_line_width;
using export_detail::svg_number;
using export_detail::SvgFrame;

namespace {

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

StrainLegendSize strain_legend_size(const SvgFrame& f, double margin, bool thinning) {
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
std::string outline_path(const BandEdges& edges, const SvgFrame& f, const UV& uv) {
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
void write_strain_legend(std::ostream& out, const SvgFrame& f, const StrainLegendSize& size,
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
                         svg_number(static_cast<double>(edge) / kStrainColourBands),
                         scale.colour(b));
    }
  }
  out << "</linearGradient></defs>\n";
  out << fmt::format("<g id=\"legend\" font-family=\"sans-serif\" font-size=\"{}\">\n",
                     svg_number(font));
  out << fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"url(#scale)\" stroke=\"#000\" "
      "stroke-width=\"{}\"/>\n",
      svg_number(x0), svg_number(y_top), svg_number(bar), svg_number(y_bottom - y_top),
      svg_number(stroke));
  // Labels centred on their heights by a baseline half a cap height lower: librsvg ignores
  // dominant-baseline, Chromium honours it.
  const auto text = [&](double x, double y, const std::string& what) {
    out << fmt::format("<text x=\"{}\" y=\"{}\">{}</text>\n", svg_number(x), svg_number(y), what);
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

  SvgFrame f{Vector2d::Constant(INFINITY), Vector2d::Constant(-INFINITY), options.margin};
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
  const double stroke = svg_line_width(size.size);
  out << fmt::format("<g id=\"strain\" stroke-width=\"{}\" stroke-linejoin=\"round\">\n",
                     svg_number(stroke));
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

}  // namespace blankflat
