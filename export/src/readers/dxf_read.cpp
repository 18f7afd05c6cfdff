#include "export/dxf_read.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <string_view>

#include "core/error.hpp"
#include "core/geometry.hpp"
#include "core/trimesh.hpp"
#include "dxf_groups.hpp"

namespace blankflat {

using Eigen::Vector2d;
using export_detail::DxfGroup;
using export_detail::DxfGroups;
using export_detail::DxfItem;
using export_detail::trimmed;

namespace {

// Coordinates, sizes, bulges and angles beyond this, in drawing units, are a broken file: the
// entity is skipped, so that no arithmetic on what is read (1.6e15 mm at most) can overflow.
constexpr double kLargest = 1e9;
constexpr const char* kOutOfRange = " out of range (a coordinate, size or angle beyond 1e9)";

bool starts_with_nocase(std::string_view s, std::string_view prefix) {
  if (s.size() < prefix.size()) return false;
  for (size_t i = 0; i < prefix.size(); ++i) {
    const char c = s[i] >= 'a' && s[i] <= 'z' ? static_cast<char>(s[i] - 'a' + 'A') : s[i];
    if (c != prefix[i]) return false;
  }
  return true;
}

LineStyle style_named(std::string_view linetype) {
  linetype = trimmed(linetype);
  if (linetype.empty() || (linetype.size() == 7 && starts_with_nocase(linetype, "BYLAYER")))
    return LineStyle::by_layer;
  if (starts_with_nocase(linetype, "CENTER")) return LineStyle::center;
  if (starts_with_nocase(linetype, "DASHED") || starts_with_nocase(linetype, "HIDDEN"))
    return LineStyle::dashed;
  return LineStyle::continuous;
}

// Millimetres per drawing unit by $INSUNITS: unitless (taken as mm), inch, foot, mile, mm, cm,
// m, km, microinch, mil, yard, angstrom, nm, micron, dm, dam, hm; other codes are taken as mm.
double millimetres_per_unit(int insunits) {
  constexpr std::array<double, 17> kMillimetres{1.0,    25.4, 304.8,   1609344.0, 1.0,   10.0,
                                                1000.0, 1e6,  25.4e-6, 0.0254,    914.4, 1e-7,
                                                1e-6,   1e-3, 100.0,   1e4,       1e5};
  return insunits >= 0 && insunits < 17 ? kMillimetres[static_cast<size_t>(insunits)] : 1.0;
}

// Entity attributes every type shares.
struct Common {
  std::string layer = "0";
  LineStyle style = LineStyle::by_layer;
  int colour = 0;
  bool paper_space = false;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // the extrusion direction
};

class DxfReader {
 public:
  DxfReader(std::istream& in, const std::string& name) : groups_(in, name), name_(name) {}

  DxfRead read() {
    bool entities = false;
    DxfItem item;
    while (groups_.next_item(item)) {
      if (item.type == "EOF") break;
      if (item.type != "SECTION")
        groups_.fail(item.line,
                     fmt::format("'{}' where a SECTION is due", DxfGroups::shown(item.type)));
      const std::string section(trimmed(DxfGroups::value_of(item, 2)));
      if (section == "HEADER") header(item);
      entities = entities || section == "ENTITIES";
      Polyline polyline;
      for (;;) {
        if (!groups_.next_item(item)) {
          groups_.fail(groups_.line(),
                       fmt::format("the file ends inside its {} section: it is cut short",
                                   DxfGroups::shown(section)));
        }
        if (section == "ENTITIES" && polyline.open && item.type != "VERTEX") finish(polyline);
        if (item.type == "ENDSEC") break;
        if (section == "TABLES" && item.type == "LAYER") layer_record(item);
        if (section == "ENTITIES") entity(item, polyline);
      }
    }
    if (!entities) {
      throw Error(name_ +
                      " has no ENTITIES section: it is no DXF drawing, or a damaged one; export "
                      "it again as an ASCII DXF",
                  ErrorCode::unreadable);
    }
    return finished();
  }

 private:
  // A POLYLINE's vertices, gathered until its SEQEND.
  struct Polyline {
    bool open = false;  // a POLYLINE was started
    bool skip = false;  // in paper space, out of the plane, in 3-D or a mesh
    Common common{};
    bool mirror = false;  // seen from below
    bool closed = false;
    std::vector<Vector2d> points{};
    std::vector<double> bulges{};
  };

  void header(const DxfItem& section) {
    for (size_t i = 0; i + 1 < section.groups.size(); ++i) {
      if (section.groups[i].code == 9 && trimmed(section.groups[i].value) == "$INSUNITS" &&
          section.groups[i + 1].code == 70) {
        scale_ = millimetres_per_unit(groups_.integer(section.groups[i + 1]));
      }
    }
  }

  void layer_record(const DxfItem& item) {
    DrawingLayer layer;
    for (const DxfGroup& g : item.groups) {
      if (g.code == 2) layer.name = g.value;
      if (g.code == 6) layer.style = style_named(g.value);
      if (g.code == 62) {
        const int colour = std::abs(groups_.integer(g));  // negative: switched off
        layer.colour = colour >= 1 && colour <= 255 ? colour : 7;
      }
    }
    if (layer.style == LineStyle::by_layer) layer.style = LineStyle::continuous;
    if (!layer.name.empty() && find_layer(drawing_, layer.name) < 0)
      drawing_.layers.push_back(layer);
  }

  Common common_of(const DxfItem& item) const {
    Common c;
    for (const DxfGroup& g : item.groups) {
      switch (g.code) {
        case 8:
          if (!g.value.empty()) c.layer = g.value;
          break;
        case 6:
          c.style = style_named(g.value);
          break;
        case 62: {
          const int colour = groups_.integer(g);
          c.colour = colour >= 1 && colour <= 255 ? colour : 0;
          break;
        }
        case 67:
          c.paper_space = groups_.integer(g) != 0;
          break;
        case 210:
        case 220:
        case 230:
          c.normal[g.code / 10 - 21] = groups_.number(g);
          break;
        default:
          break;
      }
    }
    return c;
  }

  void skip(const std::string& what) { ++skipped_[what]; }

  bool within_range(const DxfItem& item) const {
    return std::all_of(item.groups.begin(), item.groups.end(), [&](const DxfGroup& g) {
      return g.code < 10 || g.code >= 60 || std::abs(groups_.number(g)) <= kLargest;
    });
  }

  // Every entity type but LINE lies in its object coordinate system: seen from below
  // (extrusion 0,0,-1) its x runs the other way. Other planes are skipped.
  std::optional<bool> mirrored(const Common& c, const std::string& type) {
    const double n = c.normal.norm();
    if (!(n > 0.0) || std::abs(c.normal.x()) > 1e-9 * n || std::abs(c.normal.y()) > 1e-9 * n) {
      skip(type + " out of the drawing's plane");
      return std::nullopt;
    }
    return c.normal.z() < 0.0;
  }

  void entity(const DxfItem& item, Polyline& polyline) {
    const std::string& type = item.type;
    if (type == "VERTEX" && polyline.open) {
      vertex(item, polyline);
      return;
    }
    if (type == "SEQEND") return;  // a POLYLINE's end, finished above
    const bool known = type == "LINE" || type == "ARC" || type == "CIRCLE" ||
                       type == "LWPOLYLINE" || type == "POLYLINE" || type == "TEXT";
    if (!known) {
      skip(type);
      return;
    }
    if (!within_range(item)) {
      skip(type + kOutOfRange);
      if (type == "POLYLINE") polyline = {.open = true, .skip = true};
      return;
    }
    const Common common = common_of(item);
    if (common.paper_space) {
      skip(type + " in paper space");
      if (type == "POLYLINE") polyline = {.open = true, .skip = true, .common = common};
      return;
    }
    if (type == "LINE") {
      line(item, common);
      return;
    }
    const std::optional<bool> mirror = mirrored(common, type);
    if (!mirror) {
      if (type == "POLYLINE") polyline = {.open = true, .skip = true, .common = common};
      return;
    }
    if (type == "ARC" || type == "CIRCLE") {
      arc(item, common, *mirror);
    } else if (type == "LWPOLYLINE") {
      lwpolyline(item, common, *mirror);
    } else if (type == "POLYLINE") {
      polyline = {.open = true, .common = common, .mirror = *mirror};
      for (const DxfGroup& g : item.groups) {
        if (g.code != 70) continue;
        const int flags = groups_.integer(g);
        polyline.closed = (flags & 1) != 0;
        if ((flags & (8 | 16 | 64)) != 0) {
          polyline.skip = true;  // 3-D polyline, polygon mesh or polyface mesh
          skip("POLYLINE in 3-D or as a mesh");
        }
      }
    } else {
      text(item, common, *mirror);
    }
  }

  DrawingEntity& add(const Common& common, DrawingEntity::Kind kind) {
    int layer = find_layer(drawing_, common.layer);
    if (layer < 0) {
      layer = static_cast<int>(drawing_.layers.size());
      drawing_.layers.push_back({common.layer, 7, LineStyle::continuous});
    }
    DrawingEntity& e = drawing_.entities.emplace_back();
    e.kind = kind;
    e.layer = layer;
    e.style = common.style;
    e.colour = common.colour;
    return e;
  }

  // The point of groups `code` and `code` + 10 among the item's groups (0 where absent).
  Vector2d point(const DxfItem& item, int code) const {
    Vector2d p = Vector2d::Zero();
    for (const DxfGroup& g : item.groups) {
      if (g.code == code) p.x() = groups_.number(g);
      if (g.code == code + 10) p.y() = groups_.number(g);
    }
    return p;
  }

  double value(const DxfItem& item, int code, double otherwise = 0.0) const {
    for (const DxfGroup& g : item.groups) {
      if (g.code == code) otherwise = groups_.number(g);
    }
    return otherwise;
  }

  void line(const DxfItem& item, const Common& common) {
    Contour& c = add(common, DrawingEntity::Kind::line).curve;
    c.points = {point(item, 10), point(item, 11)};
    c.bulges = {0.0};
    c.closed = false;
  }

  void arc(const DxfItem& item, const Common& common, bool mirror) {
    const double sign = mirror ? -1.0 : 1.0;
    Vector2d centre = point(item, 10);
    const double radius = value(item, 40);
    if (!(radius > 0.0)) {
      skip(item.type + " of no radius");
      return;
    }
    if (item.type == "CIRCLE") {
      centre.x() *= sign;
      add(common, DrawingEntity::Kind::curve).curve = circle_contour(centre, radius, true);
      return;
    }
    const double start = value(item, 50), end = value(item, 51);
    double sweep = std::fmod(end - start, 360.0);
    if (sweep <= 0.0) sweep += 360.0;
    if (sweep >= 360.0) {
      skip("ARC of no sweep");
      return;
    }
    Contour& c = add(common, DrawingEntity::Kind::curve).curve;
    c.points = {centre + radius * unit_deg(start), centre + radius * unit_deg(end)};
    for (Vector2d& p : c.points) p.x() *= sign;
    c.bulges = {sign * std::tan(sweep * (std::numbers::pi / 720.0))};
    c.closed = false;
  }

  void lwpolyline(const DxfItem& item, const Common& common, bool mirror) {
    std::vector<Vector2d> points;
    std::vector<double> bulges;
    bool closed = false;
    for (const DxfGroup& g : item.groups) {
      if (g.code == 70) closed = (groups_.integer(g) & 1) != 0;
      if (g.code == 10) {
        points.emplace_back(groups_.number(g), 0.0);
        bulges.push_back(0.0);
      }
      if (points.empty()) continue;
      if (g.code == 20) points.back().y() = groups_.number(g);
      if (g.code == 42) bulges.back() = groups_.number(g);
    }
    add_polyline(common, item.type, std::move(points), std::move(bulges), closed, mirror);
  }

  void vertex(const DxfItem& item, Polyline& polyline) {
    if (polyline.skip) return;
    if (!within_range(item)) {
      skip("POLYLINE" + std::string(kOutOfRange));
      polyline.skip = true;
      return;
    }
    for (const DxfGroup& g : item.groups) {
      if (g.code == 70 && (groups_.integer(g) & 16) != 0) return;  // a spline's control point
    }
    polyline.points.push_back(point(item, 10));
    polyline.bulges.push_back(value(item, 42));
  }

  void finish(Polyline& polyline) {
    if (!polyline.skip) {
      add_polyline(polyline.common, "POLYLINE", std::move(polyline.points),
                   std::move(polyline.bulges), polyline.closed, polyline.mirror);
    }
    polyline = {};
  }

  // A polyline of vertices with each one's bulge to the next, without segments of no length
  // (a closed one's last vertex repeating its first, a vertex given twice).
  void add_polyline(const Common& common, const std::string& type, std::vector<Vector2d> points,
                    std::vector<double> bulges, bool closed, bool mirror) {
    Contour c;
    for (size_t i = 0; i < points.size(); ++i) {
      if (!c.points.empty() && points[i] == c.points.back()) {
        c.bulges.back() = bulges[i];  // from the same point
        continue;
      }
      c.points.push_back(points[i]);
      c.bulges.push_back(bulges[i]);
    }
    if (closed && c.points.size() > 1 && c.points.back() == c.points.front()) {
      c.points.pop_back();
      c.bulges.pop_back();
    }
    if (c.points.size() < 2) {
      skip(type + " of fewer than two points");
      return;
    }
    if (!closed) c.bulges.pop_back();
    c.closed = closed;
    if (mirror) {
      for (Vector2d& p : c.points) p.x() = -p.x();
      for (double& b : c.bulges) b = -b;
    }
    add(common, DrawingEntity::Kind::curve).curve = std::move(c);
  }

  void text(const DxfItem& item, const Common& common, bool mirror) {
    DrawingEntity& e = add(common, DrawingEntity::Kind::text);
    int horizontal = 0;
    for (const DxfGroup& g : item.groups) {
      if (g.code == 72) horizontal = groups_.integer(g);
    }
    e.centred = horizontal == 1 || horizontal == 4;  // centre, middle
    const bool aligned_point = std::any_of(item.groups.begin(), item.groups.end(),
                                           [](const DxfGroup& g) { return g.code == 11; });
    // Other alignments keep the first point, where the writer put the baseline's left end.
    e.at = point(item, e.centred && aligned_point ? 11 : 10);
    e.height = value(item, 40);
    e.angle_deg = value(item, 50);
    e.text = std::string(DxfGroups::value_of(item, 1));
    if (mirror) {
      e.at.x() = -e.at.x();
      e.angle_deg = 180.0 - e.angle_deg;
    }
  }

  // The drawing scaled to millimetres.
  DxfRead finished() {
    for (DrawingEntity& e : drawing_.entities) {
      for (Vector2d& p : e.curve.points) p *= scale_;
      e.curve.centre *= scale_;
      e.curve.radius *= scale_;
      e.at *= scale_;
      e.height *= scale_;
    }
    DxfRead out{std::move(drawing_), {}};
    for (const auto& [what, count] : skipped_)
      out.skipped.push_back(fmt::format("{} {}", count, what));
    return out;
  }

  DxfGroups groups_;
  const std::string& name_;
  double scale_ = 1.0;  // mm per drawing unit
  Drawing drawing_;
  std::map<std::string, int> skipped_;
};

}  // namespace

DxfRead read_dxf(std::istream& in, const std::string& name) { return DxfReader(in, name).read(); }

DxfRead read_dxf(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw Error(path.string() +
                    (std::filesystem::exists(path, error) ? " is no file" : " does not exist") +
                    ": give the path of a DXF file",
                ErrorCode::unreadable);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw Error(path.string() + " cannot be opened: check that it may be read",
                ErrorCode::unreadable);
  }
  return read_dxf(in, path.string());
}

}  // namespace blankflat
