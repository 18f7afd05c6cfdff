// SVG, strain map, flat mesh and report files, checked by reading them back (and rendering the
// SVGs with rsvg-convert, an independent renderer).

#include <array>
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "export/blanks.hpp"
#include "export/flat_mesh.hpp"
#include "export/fld.hpp"
#include "export/report.hpp"
#include "export/svg.hpp"
#include "mesh/io.hpp"
#include "support.hpp"
#include "test_export_parts.hpp"

using namespace blankflat;
using namespace blankflat::test;
using Catch::Matchers::Contains;
using Eigen::Vector2d;

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Width and height in pixels of a PNG, from its IHDR chunk.
std::pair<int, int> png_size(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), 24);
  auto be = [&](int at) {
    return (h[at] << 24) | (h[at + 1] << 16) | (h[at + 2] << 8) | h[at + 3];
  };
  return {be(16), be(20)};
}

// Renders `svg` with rsvg-convert at `dpi` into a PNG beside it; returns the PNG's path.
std::filesystem::path render_png(const std::filesystem::path& svg, double dpi = 254.0) {
  const auto png = svg.parent_path() / (svg.stem().string() + ".png");
  std::string out;
  std::ostringstream command;
  command << "rsvg-convert --dpi-x " << dpi << " --dpi-y " << dpi << " -o " << quoted(png) << " "
          << quoted(svg);
  const int rc = run(command.str(), &out);
  INFO(out);
  REQUIRE(rc == 0);
  return png;
}

// Renders at 254 dpi (10 px per mm); returns the PNG's pixel size.
std::pair<int, int> render(const std::filesystem::path& svg) { return png_size(render_png(svg)); }

// How far (0-255 per channel, the largest) a pixel's colour is from #rrggbb.
int colour_distance(const std::array<int, 4>& px, int hexcode) {
  int far = 0;
  for (int c = 0; c < 3; ++c)
    far = std::max(far, std::abs(px[c] - ((hexcode >> (16 - 8 * c)) & 0xff)));
  return far;
}

std::array<double, 3> svg_size(const std::string& svg) {
  std::smatch m;
  const std::regex head(
      R"re(width="([0-9.]+)mm" height="([0-9.]+)mm" viewBox="0 0 ([0-9.]+) ([0-9.]+)")re");
  REQUIRE(std::regex_search(svg, m, head));
  CHECK(std::stod(m[1]) == Approx(std::stod(m[3])));  // 1 user unit = 1 mm
  CHECK(std::stod(m[2]) == Approx(std::stod(m[4])));
  return {std::stod(m[1]), std::stod(m[2]), 0.0};
}

// The plate's flat mesh with a made-up strain field: eps1 grows with x up to 2 %.
Distortion strain_field(const FlatPart& part) {
  Distortion d;
  d.eps1.resize(part.mesh.F.rows());
  d.eps2.resize(part.mesh.F.rows());
  for (int t = 0; t < part.mesh.triangle_count(); ++t) {
    double x = 0.0;
    for (int k = 0; k < 3; ++k) x += part.uv(part.mesh.F(t, k), 0) / 3.0;
    d.eps1(t) = 0.02 * x / 120.0;
    d.eps2(t) = -0.3 * d.eps1(t);
  }
  return d;
}

// A w x h rectangle from (0, 0) as an nx x ny grid of squares, each cut into two triangles.
FlatPart grid_part(double w, double h, int nx, int ny) {
  FlatPart part;
  const int nv = (nx + 1) * (ny + 1);
  part.mesh.V.resize(nv, 3);
  part.uv.resize(nv, 2);
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      part.uv.row(j * (nx + 1) + i) << w * i / nx, h * j / ny;
      part.mesh.V.row(j * (nx + 1) + i) << w * i / nx, h * j / ny, 0.0;
    }
  }
  part.mesh.F.resize(2 * nx * ny, 3);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 2, d = a + nx + 1;
      part.mesh.F.row(2 * (j * nx + i)) << a, b, c;
      part.mesh.F.row(2 * (j * nx + i) + 1) << a, c, d;
    }
  }
  part.mesh.face_tags = Eigen::VectorXi::Zero(part.mesh.F.rows());
  return part;
}

Vector2d centroid(const FlatPart& part, int t) {
  Vector2d c = Vector2d::Zero();
  for (int k = 0; k < 3; ++k) c += part.uv.row(part.mesh.F(t, k)).transpose() / 3.0;
  return c;
}

// Centre and radius of a triangle's incircle in the flat.
std::pair<Vector2d, double> incircle(const FlatPart& part, int t) {
  std::array<Vector2d, 3> p;
  for (int k = 0; k < 3; ++k) p[k] = part.uv.row(part.mesh.F(t, k)).transpose();
  Vector2d centre = Vector2d::Zero();
  double perimeter = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double opposite = (p[(k + 1) % 3] - p[(k + 2) % 3]).norm();
    centre += opposite * p[k];
    perimeter += opposite;
  }
  const Vector2d ab = p[1] - p[0], ac = p[2] - p[0];
  return {centre / perimeter, std::abs(ab.x() * ac.y() - ab.y() * ac.x()) / perimeter};
}

// The fill colours of the strain map's paths, in order.
std::vector<std::string> fills(const std::string& svg) {
  std::vector<std::string> out;
  const size_t begin = svg.find("<g id=\"strain\"");
  const size_t end = svg.find("</g>", begin);
  const std::regex fill(R"re(<path [^>]*fill="(#[0-9a-f]{6})")re");
  for (auto it = std::sregex_iterator(svg.begin() + static_cast<std::ptrdiff_t>(begin),
                                      svg.begin() + static_cast<std::ptrdiff_t>(end), fill);
       it != std::sregex_iterator(); ++it) {
    out.push_back((*it)[1]);
  }
  return out;
}

// Pixel of the flat point p (mm) in a picture of a box from (0, 0) to (*, top) drawn with
// `margin` at `px_per_mm`.
std::pair<int, int> pixel_of(const Vector2d& p, double top, double margin, double px_per_mm) {
  return {static_cast<int>(std::floor(px_per_mm * (p.x() + margin))),
          static_cast<int>(std::floor(px_per_mm * (top - p.y() + margin)))};
}

}  // namespace

TEST_CASE("blank SVG is true size: mm width and height match the blank and its viewBox",
          "[export][svg]") {
  const Plate plate;
  const FlatPart part = plate.make();
  const std::vector<Blank> blanks = extract_blanks(part.mesh, part.uv);
  const auto dir = scratch_dir("export-svg");
  SvgOptions options;
  options.margin = 2.0;
  options.title = "plate <test>";
  write_svg(dir / "part.svg", blanks, options);
  const std::string svg = slurp(dir / "part.svg");
  const auto size = svg_size(svg);
  const BlankFigures fig = measure_blanks(blanks);
  CHECK(size[0] == Approx(fig.bbox_mm.x() + 4.0).epsilon(1e-9));
  CHECK(size[1] == Approx(fig.bbox_mm.y() + 4.0).epsilon(1e-9));
  CHECK(size[0] == Approx(plate.w + 4.0));
  CHECK(count_of(svg, "<path ") == 3);  // one per contour
  CHECK(count_of(svg, "<g id=\"outline\"") == 1);
  CHECK(count_of(svg, "<g id=\"holes\"") == 1);
  CHECK_THAT(svg, Contains("plate &lt;test&gt;"));
  // An independent renderer agrees on the size: 10 px per mm at 254 dpi.
  const auto [w, h] = render(dir / "part.svg");
  CHECK(std::abs(w - 10.0 * (plate.w + 4.0)) <= 1.0);  // renderers round the pixel size either way
  CHECK(std::abs(h - 10.0 * (plate.h + 4.0)) <= 1.0);
}

TEST_CASE("blank SVG lines are thin in librsvg too: a 2.6 mm hole stays open", "[export][svg]") {
  // A 16 x 10 mm bracket with a hole of diameter 2.6 mm.
  Blank bracket;
  bracket.outer.points = {{0.0, 0.0}, {16.0, 0.0}, {16.0, 10.0}, {0.0, 10.0}};
  bracket.outer.bulges = {0.0, 0.0, 0.0, 0.0};
  const Vector2d centre(5.0, 5.0);
  bracket.holes.push_back(circle_contour(centre, 1.3, false));
  const auto dir = scratch_dir("export-svg-thin");
  write_svg(dir / "bracket.svg", {bracket});
  // Chromium draws a non-scaling stroke's width in screen pixels and librsvg in user units
  // (mm): without one, both draw the same millimetres.
  CHECK(count_of(slurp(dir / "bracket.svg"), "vector-effect") == 0);

  const Image png = read_png(render_png(dir / "bracket.svg", 254.0));  // 10 px per mm
  REQUIRE(png.width == 180);
  REQUIRE(png.height == 120);
  // Every pixel centre 0.25 mm or more inside the hole's edge is background.
  const Vector2d middle(10.0 * (centre.x() + 1.0), 10.0 * (10.0 - centre.y() + 1.0));
  int inside = 0, inked = 0;
  for (int y = 0; y < png.height; ++y) {
    for (int x = 0; x < png.width; ++x) {
      if ((Vector2d(x + 0.5, y + 0.5) - middle).norm() > 10.5) continue;
      ++inside;
      inked += png.at(x, y)[3] > 0;
    }
  }
  CHECK(inside > 300);
  CHECK(inked == 0);
  // The hole is drawn all round: ink on the circle every 15 degrees.
  for (int k = 0; k < 24; ++k) {
    const Vector2d q = middle + 13.0 * Vector2d(std::cos(k * kPi / 12.0), std::sin(k * kPi / 12.0));
    CHECK(png.at(static_cast<int>(q.x()), static_cast<int>(q.y()))[3] >= 128);
  }
  // Line width in pixels: the coverage summed across the top and the bottom side, along the
  // pixel column at x = 12 mm (anti-aliasing spreads a line but keeps its total coverage).
  double top = 0.0, bottom = 0.0;
  for (int y = 0; y < png.height; ++y) (y < 60 ? top : bottom) += png.at(130, y)[3] / 255.0;
  INFO("line widths " << top << " and " << bottom << " px");
  CHECK(top >= 1.0);  // 0.1 mm or more: visible at 96 dpi too
  CHECK(top <= 3.0);  // 0.3 mm or less
  CHECK(bottom == Approx(top).margin(0.1));
}

TEST_CASE("strain map colours every real triangle and has a legend in percent", "[export][svg]") {
  const Plate plate;
  FlatPart part = plate.make();
  Distortion d = strain_field(part);
  // A filler triangle has no strain and is not drawn: the plate's roundest, to be seen.
  int filler = 0;
  for (int t = 0; t < part.mesh.triangle_count(); ++t) {
    if (incircle(part, t).second > incircle(part, filler).second) filler = t;
  }
  part.mesh.face_tags(filler) = kFillerTag;
  d.eps1(filler) = d.eps2(filler) = std::numeric_limits<double>::quiet_NaN();
  const auto dir = scratch_dir("export-strain");
  StrainMapOptions options;
  options.scale_percent = 2.0;
  write_strain_svg(dir / "strain.svg", part.mesh, part.uv, d, options);
  const std::string svg = slurp(dir / "strain.svg");
  for (const char* label : {">0 %<", ">0.5 %<", ">1 %<", ">1.5 %<", ">2 %<", ">strain<"})
    CHECK_THAT(svg, Contains(label));
  CHECK_THAT(svg, !Contains("\u2265"));  // nothing above the scale
  const auto size = svg_size(svg);
  CHECK(size[0] > plate.w + 2.0);  // the legend sits to the right of the mesh
  CHECK(size[1] == Approx(plate.h + 2.0));
  const Image png = read_png(render_png(dir / "strain.svg"));
  CHECK(std::abs(png.width - 10.0 * size[0]) <= 1.0);  // renderers round the pixel size either way
  // Every real triangle is painted (at its incircle's centre, where it is more than a pixel
  // wide) in the legend's colour for its band, a 31st of the scale; the filler triangle and
  // the hole are not painted.
  std::vector<int> legend;
  const std::regex stop(R"re(<stop offset="[^"]*" stop-color="#([0-9a-f]{6})"/>)re");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), stop); it != std::sregex_iterator();
       ++it) {
    legend.push_back(std::stoi((*it)[1], nullptr, 16));
  }
  REQUIRE(legend.size() == 62);  // each band's colour from its bottom to its top
  int seen = 0;
  for (int t = 0; t < part.mesh.triangle_count(); ++t) {
    const auto [centre, radius] = incircle(part, t);
    if (radius < 0.2) continue;
    ++seen;
    const auto [x, y] = pixel_of(centre, plate.h, 1.0, 10.0);
    INFO("triangle " << t);
    if (t == filler) {
      CHECK(png.at(x, y)[3] == 0);
      continue;
    }
    CHECK(png.at(x, y)[3] == 255);
    const double band = 100.0 * d.eps1(t) / 2.0 * 31.0;
    const int near =
        colour_distance(png.at(x, y), legend[2 * std::min(static_cast<int>(band), 30)]);
    CHECK((near <= 2 ||
           std::abs(band - std::round(band)) < 1e-6));  // a band's edge may go either way
  }
  CHECK(seen > part.mesh.triangle_count() / 2);
  const auto [hx, hy] = pixel_of(plate.hole, plate.h, 1.0, 10.0);
  CHECK(png.at(hx, hy)[3] == 0);

  options.quantity = StrainQuantity::thinning;
  write_strain_svg(dir / "thinning.svg", part.mesh, part.uv, d, options);
  const std::string thin = slurp(dir / "thinning.svg");
  for (const char* label : {">-2 %<", ">0 %<", ">2 %<", ">thinning<"})
    CHECK_THAT(thin, Contains(label));

  Distortion missing;
  CHECK_THROWS_AS(write_strain_svg(dir / "bad.svg", part.mesh, part.uv, missing), Error);
  CHECK_FALSE(std::filesystem::exists(dir / "bad.svg"));
}

TEST_CASE("strain map of an exact development is one colour, its scale at least 0.01 %",
          "[export][svg]") {
  const Plate plate;
  FlatPart part = plate.make();
  Distortion d = strain_field(part);
  for (int t = 0; t < part.mesh.triangle_count(); ++t) {  // solver noise, with one larger speck
    d.eps1(t) = 1e-9 * (t % 7);
    d.eps2(t) = -1e-9 * (t % 5);
  }
  d.eps1(3) = 2e-7;
  const auto dir = scratch_dir("export-strain-exact");
  write_strain_svg(dir / "strain.svg", part.mesh, part.uv, d);
  const std::string svg = slurp(dir / "strain.svg");
  // Every triangle, the speck too, in the bottom colour of the ramp (viridis, #440154).
  CHECK(fills(svg) == std::vector<std::string>{"#440154"});
  CHECK_THAT(svg, Contains(">0.01 %<") && Contains(">0.005 %<"));

  // A real strain above the floor, over a sixth of the plate, still takes the whole scale.
  for (int t = 0; t < part.mesh.triangle_count(); ++t) {
    if (centroid(part, t).x() > 100.0) d.eps1(t) = 0.02;
  }
  write_strain_svg(dir / "strained.svg", part.mesh, part.uv, d);
  const std::string strained = slurp(dir / "strained.svg");
  CHECK_THAT(strained, Contains(">2 %<") && Contains(">max 2 %<"));
  CHECK(fills(strained) ==
        std::vector<std::string>{"#440154", "#fde725"});  // the bottom and top of the ramp
}

TEST_CASE("strain map shows the larger strain where the flat pattern folds over itself",
          "[export][svg]") {
  // A 40 x 40 mm grid whose middle vertex is dragged from (20, 20) to (31, 20), across the next
  // column: two triangles flip and lie over their neighbours. The flipped triangles and the
  // column right of x = 30 strain by 1 %, the rest by 0.1 %. At (30.3, 22) a flipped triangle,
  // the column's triangle below it and a stretched one of 0.1 % overlap: 1 % shows.
  FlatPart part = grid_part(40.0, 40.0, 4, 4);
  part.uv.row(12) << 31.0, 20.0;
  Distortion d;
  d.eps1 = Eigen::VectorXd::Constant(part.mesh.triangle_count(), 0.001);
  d.eps2 = Eigen::VectorXd::Zero(part.mesh.triangle_count());
  int flipped = 0;
  for (int t = 0; t < part.mesh.triangle_count(); ++t) {
    const Vector2d a = part.uv.row(part.mesh.F(t, 0)).transpose();
    const Vector2d ab = part.uv.row(part.mesh.F(t, 1)).transpose() - a;
    const Vector2d ac = part.uv.row(part.mesh.F(t, 2)).transpose() - a;
    const bool folded = ab.x() * ac.y() - ab.y() * ac.x() < 0.0;
    flipped += folded;
    if (folded || centroid(part, t).x() > 30.0) d.eps1(t) = 0.01;
  }
  REQUIRE(flipped == 2);
  const auto dir = scratch_dir("export-strain-folded");
  write_strain_svg(dir / "folded.svg", part.mesh, part.uv, d);
  const Image png = read_png(render_png(dir / "folded.svg"));
  const auto [x, y] = pixel_of(Vector2d(30.3, 22.0), 40.0, 1.0, 10.0);
  CHECK(colour_distance(png.at(x, y), 0xfde725) <= 2);  // the top of the scale, 1 %
  // Every point of the square is under some triangle, so all of it is painted.
  int open = 0;
  for (int py = 15; py < 405; ++py) {
    for (int px = 15; px < 405; ++px) open += png.at(px, py)[3] < 245;
  }
  CHECK(open == 0);
}

TEST_CASE("strain map scale ignores an outlier triangle, and the legend names it",
          "[export][svg]") {
  // 120 x 80 mm in 4800 triangles, strain growing with x up to 2 %, one triangle at 500000 %.
  FlatPart part = grid_part(120.0, 80.0, 60, 40);
  Distortion d = strain_field(part);
  int outlier = 0;
  for (int t = 0; t < part.mesh.triangle_count(); ++t) {
    if ((centroid(part, t) - Vector2d(30.5, 40.5)).norm() <
        (centroid(part, outlier) - Vector2d(30.5, 40.5)).norm()) {
      outlier = t;
    }
  }
  d.eps1(outlier) = 5000.0;
  const auto dir = scratch_dir("export-strain-outlier");
  write_strain_svg(dir / "strain.svg", part.mesh, part.uv, d);
  const std::string svg = slurp(dir / "strain.svg");
  INFO(svg.substr(svg.find("<g id=\"legend\"")));
  CHECK_THAT(svg, Contains(">max 500000 %<"));
  // The top of the scale is where 99 % of the area is below: x near 119 mm, so near 1.98 %,
  // and labelled as the clip.
  std::smatch m;
  REQUIRE(std::regex_search(svg, m, std::regex("\u2265 ([0-9.]+) %<")));
  CHECK(std::stod(m[1]) > 1.9);
  CHECK(std::stod(m[1]) <= 2.0);
  const std::vector<std::string> colours = fills(svg);
  CHECK(std::set<std::string>(colours.begin(), colours.end()).size() >=
        25);  // the rest is not one colour

  const Image png = read_png(render_png(dir / "strain.svg"));
  const auto [ox, oy] = pixel_of(centroid(part, outlier), 80.0, 1.0, 10.0);
  CHECK(colour_distance(png.at(ox, oy), 0xfde725) <= 2);  // above the scale: its top colour
  const auto [mx, my] = pixel_of(Vector2d(60.3, 19.4), 80.0, 1.0, 10.0);
  CHECK(colour_distance(png.at(mx, my), 0x21918c) <= 2);  // 1 %, half the scale: viridis' middle
}

TEST_CASE("strain map legend stays inside the picture for tall, wide and tiny blanks",
          "[export][svg]") {
  struct Shape {
    double w, h;
  };
  const StrainQuantity quantity = GENERATE(StrainQuantity::strain, StrainQuantity::thinning);
  for (const Shape shape :
       {Shape{120.0, 80.0}, Shape{10.0, 400.0}, Shape{600.0, 8.0}, Shape{0.6, 0.4}}) {
    std::ostringstream name;
    name << "export-strain-legend-" << shape.w << "x" << shape.h
         << (quantity == StrainQuantity::strain ? "-strain" : "-thinning");
    INFO(shape.w << " x " << shape.h
                 << (quantity == StrainQuantity::strain ? " strain" : " thinning"));
    // Small strains with long labels ("-0.00617 %"), and outliers both ways for the longest
    // legend: clip marks and "max" / "min" lines.
    FlatPart part = grid_part(shape.w, shape.h, 16, 16);
    Distortion d;
    d.eps1.resize(part.mesh.triangle_count());
    d.eps2.resize(part.mesh.triangle_count());
    for (int t = 0; t < part.mesh.triangle_count(); ++t) {
      d.eps1(t) = 1.234e-4 * (2.0 * centroid(part, t).x() / shape.w - 1.0);
      d.eps2(t) = 0.0;
    }
    d.eps1(7) = 5123.4;
    d.eps1(300) = -5123.4;
    const auto dir = scratch_dir(name.str());
    StrainMapOptions options;
    options.quantity = quantity;
    options.title = "legend";
    write_strain_svg(dir / "map.svg", part.mesh, part.uv, d, options);
    const std::string svg = slurp(dir / "map.svg");
    CHECK_THAT(svg, Contains(">max 512340 %<"));
    if (quantity == StrainQuantity::thinning) CHECK_THAT(svg, Contains(">min -512340 %<"));
    // Draw the picture with a wide empty border (the viewBox grown by half each way) and look
    // for ink outside the picture's own box: text that would be cut off.
    const auto size = svg_size(svg);
    const double w = size[0], h = size[1];
    std::ostringstream header;
    header << "width=\"" << 2.0 * w << "mm\" height=\"" << 2.0 * h << "mm\" viewBox=\"" << -0.5 * w
           << " " << -0.5 * h << " " << 2.0 * w << " " << 2.0 * h << "\"";
    std::ofstream(dir / "wide.svg") << std::regex_replace(
        svg, std::regex(R"re(width="[0-9.]+mm" height="[0-9.]+mm" viewBox="[^"]*")re"),
        header.str(), std::regex_constants::format_first_only);
    const double px_per_mm = 1600.0 / (2.0 * std::max(w, h));
    const Image png = read_png(render_png(dir / "wide.svg", 25.4 * px_per_mm));
    int outside = 0, legend = 0;
    for (int y = 0; y < png.height; ++y) {
      for (int x = 0; x < png.width; ++x) {
        if (png.at(x, y)[3] == 0) continue;
        const double sx = x / px_per_mm - 0.5 * w,
                     sy = y / px_per_mm - 0.5 * h;  // the pixel's corner
        const double pixel = 1.0 / px_per_mm;
        if (sx + pixel < 0.0 || sx > w || sy + pixel < 0.0 || sy > h) ++outside;
        if (sx > shape.w + 2.0) ++legend;  // right of the map and its margin
      }
    }
    CHECK(legend > 100);
    CHECK(outside == 0);
  }
}

TEST_CASE("strain map of a 60k-triangle mesh stays small and has no seams", "[export][svg]") {
  // A 1000 x 600 mm panel in 59840 triangles: a smooth strain bowl up to 1.5 %, solver noise of
  // 0.02 % on every triangle and a few outliers.
  FlatPart part = grid_part(1000.0, 600.0, 220, 136);
  Distortion d;
  d.eps1.resize(part.mesh.triangle_count());
  d.eps2.resize(part.mesh.triangle_count());
  std::mt19937 noise(7);
  for (int t = 0; t < part.mesh.triangle_count(); ++t) {
    const Vector2d c = centroid(part, t);
    const double bowl =
        0.0075 * (std::pow((c.x() - 500.0) / 500.0, 2) + std::pow((c.y() - 300.0) / 300.0, 2));
    d.eps1(t) = bowl + 2e-4 * (static_cast<double>(noise()) / std::mt19937::max() - 0.5);
    d.eps2(t) = -0.3 * d.eps1(t);
  }
  for (int t : {100, 20000, 45000}) d.eps1(t) = 5000.0;
  const auto dir = scratch_dir("export-strain-big");
  write_strain_svg(dir / "panel.svg", part.mesh, part.uv, d);
  const auto bytes = std::filesystem::file_size(dir / "panel.svg");
  INFO(bytes << " bytes");
  CHECK(bytes < 2'500'000);
  // Drawn at 1 px per mm, no pixel of the panel (but its outermost) lets more than 4 % of the
  // background through: the colour bands meet without anti-aliasing seams (without their
  // strokes some 30 % shows through, with strokes half as wide 6 %).
  const Image png = read_png(render_png(dir / "panel.svg", 25.4));
  int seams = 0;
  for (int y = 2; y < 600; ++y) {
    for (int x = 2; x < 1000; ++x) seams += png.at(x, y)[3] < 245;
  }
  CHECK(seams == 0);
}

// An open box, w x d x h, two triangles per face: the bottom at z = 0 and the rim at z = h, or
// turned over (rim at z = -h). Each triangle's strain puts it in the crack zone when it touches
// the rim (every wall triangle does), else in the safe zone; one more triangle is filler.
namespace {

struct OpenBox {
  TriMesh mesh;
  FormedStrains strains;
};

OpenBox open_box(double w, double d, double h, bool turned_over) {
  const double z = turned_over ? -h : h;
  OpenBox box;
  box.mesh.V.resize(9, 3);
  for (int i = 0; i < 8; ++i) box.mesh.V.row(i) << w * (i & 1), d * ((i >> 1) & 1), z * (i >> 2);
  box.mesh.V.row(8) << w / 2, d / 2, 0.0;  // the filler's third corner
  const int quads[5][4] = {{0, 2, 3, 1}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  box.mesh.F.resize(11, 3);
  box.mesh.face_tags = Eigen::VectorXi::Zero(11);
  for (int q = 0; q < 5; ++q) {
    box.mesh.F.row(2 * q) << quads[q][0], quads[q][1], quads[q][2];
    box.mesh.F.row(2 * q + 1) << quads[q][0], quads[q][2], quads[q][3];
  }
  box.mesh.F.row(10) << 0, 1, 8;
  box.mesh.face_tags(10) = kFillerTag;
  std::vector<double> major(11), minor(11, 0.0);
  for (int t = 0; t < 11; ++t) {
    bool rim = false;
    for (int k = 0; k < 3; ++k) rim = rim || box.mesh.F(t, k) >= 4;
    major[static_cast<size_t>(t)] = rim && t != 10 ? 0.6 : 0.1;
  }
  box.strains = formed_strains(box.mesh, major, minor);
  return box;
}

}  // namespace

TEST_CASE("zone view draws each real triangle once in its zone, seen from the open side",
          "[export][svg][forming]") {
  const FormingLimitOptions limits;
  const FormingLimitCurve curve = forming_limit_curve(limits, 0.22, 1.0);
  REQUIRE(forming_zone(0.6, 0.0, curve, limits) == FormingZone::crack);
  REQUIRE(forming_zone(0.1, 0.0, curve, limits) == FormingZone::safe);
  const auto dir = scratch_dir("export-zones");
  for (const bool turned_over : {false, true}) {
    INFO((turned_over ? "rim below" : "rim above"));
    const OpenBox box = open_box(100, 60, 30, turned_over);
    const auto path = dir / (turned_over ? "below.svg" : "above.svg");
    // Straight down the draw axis, so the order is plain: from the rim's side the bottom is
    // farthest, drawn first; seen from the other side it would be nearest, drawn last.
    write_zone_view_svg(path, box.mesh, box.strains, curve, limits,
                        {.title = "box", .tilt_deg = 0.0});
    const std::string svg = slurp(path);
    CHECK(count_of(svg, "<path class=\"z0") == 8);  // the walls, each triangle at the rim
    CHECK(count_of(svg, "<path class=\"z2") == 2);  // the bottom; the filler is not drawn
    CHECK(count_of(svg, "<path ") == 10);
    // Areas: walls 2 (100 + 60) 30 = 9600 mm2, bottom 6000 mm2.
    CHECK_THAT(svg, Contains("crack 61.5 %"));
    CHECK_THAT(svg, Contains("safe 38.5 %"));
    size_t at = 0;
    for (int k = 0; k < 2; ++k) {
      at = svg.find("<path class=\"", at) + 13;
      CHECK(svg.substr(at, 2) == "z2");
    }
    const Image png = read_png(render_png(path));
    CHECK(png.width > 0);
  }
}

TEST_CASE("flat mesh OBJ and PLY carry 3D and flat positions", "[export][mesh]") {
  const Plate plate;
  FlatPart part = plate.make();
  part.mesh.face_tags(0) = kFillerTag;
  // Lift the plate into a tilted plane so 3D and flat differ.
  for (Eigen::Index v = 0; v < part.mesh.V.rows(); ++v) part.mesh.V(v, 2) = 0.5 * part.mesh.V(v, 0);
  const auto dir = scratch_dir("export-mesh");
  write_flat_obj(dir / "flat.obj", part.mesh, part.uv);
  std::ifstream obj(dir / "flat.obj");
  std::vector<Eigen::Vector3d> v;
  std::vector<Vector2d> vt;
  int faces = 0;
  for (std::string line; std::getline(obj, line);) {
    std::istringstream s(line);
    std::string kind;
    s >> kind;
    if (kind == "v") {
      Eigen::Vector3d p;
      s >> p.x() >> p.y() >> p.z();
      v.push_back(p);
    } else if (kind == "vt") {
      Vector2d p;
      s >> p.x() >> p.y();
      vt.push_back(p);
    } else if (kind == "f") {
      ++faces;
      std::string corner;
      s >> corner;
      const auto slash = corner.find('/');
      CHECK(corner.substr(0, slash) == corner.substr(slash + 1));
    }
  }
  REQUIRE(v.size() == static_cast<size_t>(part.mesh.vertex_count()));
  REQUIRE(vt.size() == v.size());
  CHECK(faces == part.mesh.triangle_count() - 1);
  for (size_t i = 0; i < v.size(); i += 17) {
    CHECK((v[i] - part.mesh.V.row(static_cast<Eigen::Index>(i)).transpose()).norm() < 1e-6);
    CHECK((vt[i] - part.uv.row(static_cast<Eigen::Index>(i)).transpose()).norm() < 1e-6);
  }

  FlatMeshOptions flat;
  flat.positions = MeshPositions::flat;
  flat.include_filler = true;
  write_flat_ply(dir / "flat.ply", part.mesh, part.uv, flat);
  std::ifstream ply(dir / "flat.ply");
  std::string line;
  int vertices = -1, face_count = -1;
  while (std::getline(ply, line) && line != "end_header") {
    std::istringstream s(line);
    std::string a, b;
    int n;
    if (s >> a >> b >> n && a == "element") (b == "vertex" ? vertices : face_count) = n;
  }
  CHECK(vertices == part.mesh.vertex_count());
  CHECK(face_count == part.mesh.triangle_count());
  std::getline(ply, line);
  std::istringstream first(line);
  double x, y, z, u, w;
  first >> x >> y >> z >> u >> w;
  CHECK(x == Approx(part.uv(0, 0)));
  CHECK(z == 0.0);
  CHECK(u == Approx(part.uv(0, 0)));
  CHECK(w == Approx(part.uv(0, 1)));

  // Read back by blankflat's own reader, the flat mesh keeps every triangle's tag.
  REQUIRE(part.mesh.face_tags.size() == part.mesh.F.rows());
  REQUIRE((part.mesh.face_tags.array() != kNoFaceTag).any());
  const TriMesh back = read_mesh(dir / "flat.ply");
  REQUIRE(back.triangle_count() == part.mesh.triangle_count());
  REQUIRE(back.face_tags.size() == part.mesh.face_tags.size());
  CHECK(back.face_tags == part.mesh.face_tags);
}

TEST_CASE("report has the fixed keys and the blank's exact figures", "[export][report]") {
  const Plate plate;
  const FlatPart part = plate.make();
  FlatResult flat;
  flat.uv = part.uv;
  flat.iterations = 7;
  flat.converged = false;
  flat.initial_seconds = 0.25;
  flat.fem_seconds = 1.5;
  flat.distortion.strain_max_percent = 0.8;
  flat.distortion.flipped_triangles = 0;
  const std::vector<Blank> blanks = extract_blanks(part.mesh, part.uv);
  ReportInfo info;
  info.input = "plate.step";
  info.warnings = {"read: one face skipped"};
  const auto dir = scratch_dir("export-report");
  write_report(dir / "part.json", make_report(part.mesh, flat, blanks, info));
  const nlohmann::json r = nlohmann::json::parse(slurp(dir / "part.json"));

  const std::map<std::string, std::vector<std::string>> keys = {
      {"mesh", {"vertices", "triangles", "filled_holes"}},
      {"flatten", {"iterations", "converged", "initial_seconds", "fem_seconds"}},
      {"distortion",
       {"angle", "area", "strain_rms_percent", "strain_max_percent", "area_change_percent",
        "thinning_max_percent", "flipped_triangles"}},
      {"blank",
       {"area_mm2", "perimeter_mm", "bbox_mm", "min_rect_mm", "outer_contours", "inner_contours"}}};
  for (const auto& [group, names] : keys) {
    REQUIRE(r.contains(group));
    for (const std::string& name : names) CHECK(r[group].contains(name));
  }
  CHECK(r["input"] == "plate.step");
  CHECK(r["units"] == "mm");
  CHECK(r["mesh"]["vertices"] == part.mesh.vertex_count());
  CHECK(r["mesh"]["filled_holes"] == 0);
  CHECK(r["flatten"]["iterations"] == 7);
  CHECK(r["flatten"]["converged"] == false);
  CHECK(r["distortion"]["strain_max_percent"] == 0.8);
  const auto& b = r["blank"];
  CHECK(b["area_mm2"].get<double>() == Approx(plate.area()).epsilon(1e-9));
  CHECK(b["perimeter_mm"].get<double>() == Approx(plate.outer_length()).epsilon(1e-9));
  CHECK(b["cut_length_mm"].get<double>() ==
        Approx(plate.outer_length() + plate.hole_length() + plate.slot_length()).epsilon(1e-9));
  CHECK(b["bbox_mm"][0].get<double>() == Approx(plate.w));
  CHECK(b["bbox_mm"][1].get<double>() == Approx(plate.h));
  // The rounded corners stay inside the box, so the minimum rectangle is the box.
  CHECK(b["min_rect_mm"][0].get<double>() == Approx(plate.w).epsilon(1e-6));
  CHECK(b["min_rect_mm"][1].get<double>() == Approx(plate.h).epsilon(1e-6));
  CHECK(b["outer_contours"] == 1);
  CHECK(b["inner_contours"] == 2);
  CHECK(b["circles"] == 1);
  CHECK(b["arcs"] == 6);
  CHECK(b["lines"] == 6);
  REQUIRE(r["warnings"].size() == 2);  // the reader's, and non-convergence
  CHECK(r["warnings"][0] == "read: one face skipped");
  CHECK_THAT(r["warnings"][1].get<std::string>(), Contains("did not reach equilibrium"));
  CHECK(r["blanks"].size() == 1);

  // Two filler triangles that share an edge are one filled hole; they are not counted as mesh.
  TriMesh filled = part.mesh;
  const int t0 = 0;
  int t1 = -1;
  for (int t = 1; t < filled.triangle_count() && t1 < 0; ++t) {
    int shared = 0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) shared += filled.F(t, i) == filled.F(t0, j);
    if (shared == 2) t1 = t;
  }
  REQUIRE(t1 > 0);
  filled.face_tags(t0) = filled.face_tags(t1) = kFillerTag;
  const nlohmann::json f = make_report(filled, flat, blanks, info);
  CHECK(f["mesh"]["filled_holes"] == 1);
  CHECK(f["mesh"]["triangles"] == part.mesh.triangle_count() - 2);
}

TEST_CASE("writing into a missing folder fails cleanly", "[export]") {
  const Plate plate;
  const FlatPart part = plate.make();
  const std::vector<Blank> blanks = extract_blanks(part.mesh, part.uv);
  const auto dir = scratch_dir("export-missing") / "no" / "such";
  CHECK_THROWS_AS(write_svg(dir / "part.svg", blanks), Error);
  CHECK_THROWS_AS(write_flat_obj(dir / "part.obj", part.mesh, part.uv), Error);
}
