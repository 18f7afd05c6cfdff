#include "export/fld.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <ostream>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/edge_key.hpp"
#include "export/html.hpp"
#include "svg_head.hpp"

namespace blankflat {

namespace {

std::string num(double v) { return fmt::format("{:.3f}", v); }

// The zones' colours with each one's share of `area` (per zone, in FormingZone's order), and
// FLC0, from (x, y) down.
void write_legend(std::ostream& out, double x, double y,
                  const std::array<double, kFormingZoneCount>& area, double flc0) {
  double total = 0.0;
  for (double a : area) total += a;
  out << "<g>\n"
      << fmt::format("<text x=\"{}\" y=\"{}\" font-weight=\"bold\">zones (area)</text>\n", num(x),
                     num(y + 3));
  for (int z = 0; z < kFormingZoneCount; ++z) {
    const auto zone = static_cast<FormingZone>(z);
    const double at = y + 10 + 7 * z;
    out << fmt::format("<rect x=\"{}\" y=\"{}\" width=\"4\" height=\"4\" fill=\"{}\"/>\n", num(x),
                       num(at - 3.2), zone_colour(zone));
    std::string name(zone_name(zone));
    std::replace(name.begin(), name.end(), '_', ' ');
    out << fmt::format("<text x=\"{}\" y=\"{}\">{} {:.1f} %</text>\n", num(x + 6), num(at), name,
                       total > 0 ? 100.0 * area[static_cast<size_t>(z)] / total : 0.0);
  }
  out << fmt::format("<text x=\"{}\" y=\"{}\">FLC0 {:.1f} % (true)</text>\n</g>\n", num(x),
                     num(y + 52), 100 * flc0);
}

}  // namespace

FormedStrains formed_strains(const TriMesh& mesh, const std::vector<double>& major,
                             const std::vector<double>& minor) {
  FormedStrains out{major, minor, std::vector<double>(major.size(), 0.0)};
  for (int t = 0; t < mesh.triangle_count() && t < static_cast<int>(major.size()); ++t) {
    if (is_filler(mesh, t)) continue;
    out.area[static_cast<size_t>(t)] = triangle_area(mesh, t);
  }
  return out;
}

const char* zone_colour(FormingZone zone) {
  switch (zone) {
    case FormingZone::crack:
      return "#d62728";
    case FormingZone::marginal:
      return "#f2b705";
    case FormingZone::safe:
      return "#2ca02c";
    case FormingZone::insufficient_stretch:
      return "#9e9e9e";
    case FormingZone::wrinkle_tendency:
      return "#7b4fc9";
  }
  return "#000000";
}

void write_fld_svg(std::ostream& out, const FormedStrains& strains, const FormingLimitCurve& curve,
                   const FormingLimitOptions& limits, const FldOptions& options) {
  // The plot spans the strains met and the curve's knee, in whole tenths.
  double minor_lo = -0.2, minor_hi = 0.2, major_hi = curve.flc0 + limits.margin + 0.1;
  double major_lo = 0.0;
  for (size_t t = 0; t < strains.major.size(); ++t) {
    if (!(strains.area[t] > 0)) continue;
    minor_lo = std::min(minor_lo, strains.minor[t]);
    minor_hi = std::max(minor_hi, strains.minor[t]);
    major_hi = std::max(major_hi, strains.major[t]);
    major_lo = std::min(major_lo, strains.major[t]);
  }
  const auto tenth_down = [](double v) { return std::floor(v * 10.0 - 1e-9) / 10.0; };
  const auto tenth_up = [](double v) { return std::ceil(v * 10.0 + 1e-9) / 10.0; };
  minor_lo = tenth_down(minor_lo), minor_hi = tenth_up(minor_hi);
  major_lo = tenth_down(major_lo), major_hi = tenth_up(major_hi);
  const double side = options.size_mm, pad = 18.0, legend = 70.0;
  const double sx = side / (minor_hi - minor_lo), sy = side / (major_hi - major_lo);
  const auto X = [&](double minor) { return pad + (minor - minor_lo) * sx; };
  const auto Y = [&](double major) { return pad + (major_hi - major) * sy; };
  const double width = side + 2 * pad + legend, height = side + 2 * pad;
  export_detail::open_svg(out, width, height, options.title,
                          "font-family=\"sans-serif\" font-size=\"3.5\"");
  out << fmt::format("<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"white\"/>\n",
                     num(width), num(height));
  // The curve and the margin below it, sampled across the plot.
  const int samples = 200;
  std::string flc, marginal;
  for (int i = 0; i <= samples; ++i) {
    const double minor = minor_lo + (minor_hi - minor_lo) * i / samples;
    const double limit = curve.major_limit(minor);
    flc += fmt::format("{}{},{}", i ? " " : "", num(X(minor)), num(Y(limit)));
    marginal += fmt::format("{}{},{}", i ? " " : "", num(X(minor)), num(Y(limit - limits.margin)));
  }
  // Everything drawn in the plot stays inside its square.
  out << fmt::format(
      "<defs><clipPath id=\"plot\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/>"
      "</clipPath></defs>\n<g clip-path=\"url(#plot)\">\n",
      num(pad), num(pad), num(side), num(side));
  // Tints: above the curve, the marginal band, and the thickening side of major = -minor.
  out << fmt::format("<polygon points=\"{} {},{} {},{}\" fill=\"{}\" fill-opacity=\"0.12\"/>\n",
                     flc, num(X(minor_hi)), num(Y(major_hi)), num(X(minor_lo)), num(Y(major_hi)),
                     zone_colour(FormingZone::crack));
  out << fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"0.6\"/>\n",
                     flc, zone_colour(FormingZone::crack));
  out << fmt::format(
      "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"0.4\" "
      "stroke-dasharray=\"2 1\"/>\n",
      marginal, zone_colour(FormingZone::marginal));
  const double d = std::min(-minor_lo, major_hi);  // major = -minor from the origin up-left
  out << fmt::format(
      "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"0.4\" "
      "stroke-dasharray=\"1 1\"/>\n",
      num(X(0)), num(Y(0)), num(X(-d)), num(Y(d)), zone_colour(FormingZone::wrinkle_tendency));
  const double box = limits.insufficient_stretch;
  out << fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"{}\" "
      "stroke-width=\"0.3\"/>\n",
      num(X(-box)), num(Y(box)), num(2 * box * sx), num(2 * box * sy),
      zone_colour(FormingZone::insufficient_stretch));
  out << "</g>\n";
  // Axes with a tick every tenth.
  out << "<g stroke=\"#444\" stroke-width=\"0.25\">\n";
  out << fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\"/>\n",
                     num(pad), num(pad), num(side), num(side));
  out << fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\"/>\n", num(X(0)), num(pad),
                     num(pad + side));
  if (major_lo < 0)
    out << fmt::format("<line x1=\"{1}\" y1=\"{0}\" x2=\"{2}\" y2=\"{0}\"/>\n", num(Y(0)), num(pad),
                       num(pad + side));
  out << "</g>\n<g fill=\"#222\">\n";
  // Ticks at whole tenths, counted so that no rounding writes "-0".
  for (int k = static_cast<int>(std::lround(minor_lo * 10)); k <= std::lround(minor_hi * 10); ++k)
    out << fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n",
                       num(X(k / 10.0)), num(pad + side + 5), 10 * k);
  for (int k = static_cast<int>(std::lround(major_lo * 10)); k <= std::lround(major_hi * 10); ++k)
    out << fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>\n", num(pad - 1.5),
                       num(Y(k / 10.0) + 1.2), 10 * k);
  out << fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">minor true strain %</text>\n",
                     num(pad + side / 2), num(height - 2));
  out << fmt::format(
      "<text transform=\"translate({} {}) rotate(-90)\" text-anchor=\"middle\">major true strain "
      "%</text>\n",
      num(4), num(pad + side / 2));
  out << "</g>\n";
  // The triangles, and the area of each zone.
  std::array<double, kFormingZoneCount> area{};
  out << "<g fill-opacity=\"0.7\" clip-path=\"url(#plot)\">\n";
  for (size_t t = 0; t < strains.major.size(); ++t) {
    if (!(strains.area[t] > 0)) continue;
    const FormingZone zone = forming_zone(strains.major[t], strains.minor[t], curve, limits);
    area[static_cast<size_t>(zone)] += strains.area[t];
    out << fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"0.5\" fill=\"{}\"/>\n",
                       num(X(strains.minor[t])), num(Y(strains.major[t])), zone_colour(zone));
  }
  out << "</g>\n";
  write_legend(out, pad + side + 6, pad, area, curve.flc0);
  out << "</svg>\n";
}

void write_fld_svg(const std::filesystem::path& path, const FormedStrains& strains,
                   const FormingLimitCurve& curve, const FormingLimitOptions& limits,
                   const FldOptions& options) {
  write_file_atomically(
      path, [&](std::ostream& out) { write_fld_svg(out, strains, curve, limits, options); });
}

namespace {

Eigen::Vector3d corner(const TriMesh& mesh, int t, int k) { return mesh.V.row(mesh.F(t, k)); }

Eigen::Vector3d centre(const TriMesh& mesh, int t) {
  return (corner(mesh, t, 0) + corner(mesh, t, 1) + corner(mesh, t, 2)) / 3.0;
}

// The directions of the picture's right and up, and the one towards the eye.
struct ZoneView {
  Eigen::Vector3d right, up, towards_eye;
};

// The part's axes are the principal directions of its area, least spread first; it is seen
// along the first, tilted by `tilt_deg` towards the last.
ZoneView zone_view(const TriMesh& mesh, const FormedStrains& strains, const std::vector<int>& shown,
                   double tilt_deg) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double total = 0.0;
  for (int t : shown) {
    mean += strains.area[static_cast<size_t>(t)] * centre(mesh, t);
    total += strains.area[static_cast<size_t>(t)];
  }
  if (total > 0) mean /= total;
  Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
  for (int t : shown) {
    const Eigen::Vector3d d = centre(mesh, t) - mean;
    spread += strains.area[static_cast<size_t>(t)] * d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes(spread);
  Eigen::Vector3d draw = axes.eigenvectors().col(0), across = axes.eigenvectors().col(2);
  // Seen from the side of the open edges (the edges of one triangle): a cup from its rim.
  std::vector<EdgeKey> edges;
  for (int t : shown)
    for (int k = 0; k < 3; ++k) edges.push_back(edge_key(mesh.F(t, k), mesh.F(t, (k + 1) % 3)));
  std::sort(edges.begin(), edges.end());
  Eigen::Vector3d rim = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1)
      rim += 0.5 * (mesh.V.row(key_lo(edges[i])) + mesh.V.row(key_hi(edges[i]))).transpose() - mean;
    i = j;
  }
  if (rim.dot(draw) < 0) draw = -draw;
  const double tilt = tilt_deg * std::numbers::pi / 180.0;
  ZoneView view;
  view.towards_eye = std::cos(tilt) * draw + std::sin(tilt) * across;
  view.up = (draw - draw.dot(view.towards_eye) * view.towards_eye).normalized();
  view.right = view.up.cross(view.towards_eye);
  return view;
}

// A style class per zone and shade, z<zone><shade>: the zone's colour, `shades` levels of light.
// A stroke of the fill's colour closes the hairlines antialiasing leaves between triangles.
void write_zone_styles(std::ostream& out, int shades) {
  out << "<style>path{stroke-width:0.12;stroke-linejoin:round}";
  for (int z = 0; z < kFormingZoneCount; ++z) {
    unsigned rgb = 0;
    std::sscanf(zone_colour(static_cast<FormingZone>(z)) + 1, "%x", &rgb);
    for (int k = 0; k < shades; ++k) {
      const double light = 0.45 + 0.55 * (k + 0.5) / shades;
      const auto channel = [&](int shift) {
        return static_cast<int>(std::lround(((rgb >> shift) & 0xff) * light));
      };
      const std::string colour =
          fmt::format("#{:02x}{:02x}{:02x}", channel(16), channel(8), channel(0));
      out << fmt::format(".z{}{}{{fill:{};stroke:{}}}", z, k, colour, colour);
    }
  }
  out << "</style>\n";
}

}  // namespace

void write_zone_view_svg(std::ostream& out, const TriMesh& mesh, const FormedStrains& strains,
                         const FormingLimitCurve& curve, const FormingLimitOptions& limits,
                         const ZoneViewOptions& options) {
  std::vector<int> shown;
  for (int t = 0; t < mesh.triangle_count() && t < static_cast<int>(strains.area.size()); ++t)
    if (strains.area[static_cast<size_t>(t)] > 0) shown.push_back(t);
  const ZoneView view = zone_view(mesh, strains, shown, options.tilt_deg);
  const Eigen::Vector3d &right = view.right, &up = view.up, &towards_eye = view.towards_eye;
  // Projected, the box of the view.
  Eigen::Vector2d lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
  for (int t : shown)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d p(corner(mesh, t, k).dot(right), corner(mesh, t, k).dot(up));
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  if (shown.empty()) lo = hi = Eigen::Vector2d::Zero();
  const double pad = 6.0, legend = 70.0, extent = std::max((hi - lo).maxCoeff(), 1e-9);
  const double scale = options.width_mm / extent;
  const double width = options.width_mm + 2 * pad + legend,
               height = std::max((hi.y() - lo.y()) * scale, 60.0) + 2 * pad;
  // Back to front, each in its zone's colour at one of a few shades of its slope to the view.
  std::vector<double> depth(static_cast<size_t>(mesh.triangle_count()), 0.0);
  for (int t : shown) depth[static_cast<size_t>(t)] = centre(mesh, t).dot(towards_eye);
  std::sort(shown.begin(), shown.end(), [&](int a, int b) {
    return depth[static_cast<size_t>(a)] < depth[static_cast<size_t>(b)];
  });
  constexpr int kShades = 8;
  export_detail::open_svg(out, width, height, options.title,
                          "font-family=\"sans-serif\" font-size=\"3.5\"");
  write_zone_styles(out, kShades);
  out << fmt::format("<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"white\"/>\n<g>\n",
                     num(width), num(height));
  std::array<double, kFormingZoneCount> area{};
  const auto X = [&](const Eigen::Vector3d& p) { return pad + (p.dot(right) - lo.x()) * scale; };
  const auto Y = [&](const Eigen::Vector3d& p) { return pad + (hi.y() - p.dot(up)) * scale; };
  for (int t : shown) {
    const auto u = static_cast<size_t>(t);
    const FormingZone zone = forming_zone(strains.major[u], strains.minor[u], curve, limits);
    area[static_cast<size_t>(zone)] += strains.area[u];
    const Eigen::Vector3d normal =
        (corner(mesh, t, 1) - corner(mesh, t, 0)).cross(corner(mesh, t, 2) - corner(mesh, t, 0));
    const double facing = normal.norm() > 0 ? std::abs(normal.normalized().dot(towards_eye)) : 0;
    const int shade = std::min(kShades - 1, static_cast<int>(facing * kShades));
    out << fmt::format(
        "<path class=\"z{}{}\" d=\"M{:.1f} {:.1f}L{:.1f} {:.1f}L{:.1f} {:.1f}z\"/>\n",
        static_cast<int>(zone), shade, X(corner(mesh, t, 0)), Y(corner(mesh, t, 0)),
        X(corner(mesh, t, 1)), Y(corner(mesh, t, 1)), X(corner(mesh, t, 2)), Y(corner(mesh, t, 2)));
  }
  out << "</g>\n";
  write_legend(out, pad + options.width_mm + 6, pad, area, curve.flc0);
  out << "</svg>\n";
}

void write_zone_view_svg(const std::filesystem::path& path, const TriMesh& mesh,
                         const FormedStrains& strains, const FormingLimitCurve& curve,
                         const FormingLimitOptions& limits, const ZoneViewOptions& options) {
  write_file_atomically(path, [&](std::ostream& out) {
    write_zone_view_svg(out, mesh, strains, curve, limits, options);
  });
}

}  // namespace blankflat
