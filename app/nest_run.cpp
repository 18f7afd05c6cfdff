#include "nest_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/geometry.hpp"
#include "export/dxf.hpp"
#include "export/layers.hpp"
#include "export/nest_view.hpp"
#include "nest/check.hpp"
#include "nest/nest_strip.hpp"

namespace blankflat::app {

namespace fs = std::filesystem;
using Eigen::Vector2d;
using nlohmann::json;

namespace {

constexpr const char* kSheetLayer = "SHEET";
constexpr int kSheetColour = 8;
constexpr const char* kNestReport = "nest.json";
constexpr const char* kNestPage = "nest.html";
constexpr const char* kGroupPicture = "nest.svg";

// The blanks of one thickness and material.
struct Group {
  double thickness = 0.0;
  std::string material;
  std::string folder, title;
  std::vector<int> blanks;  // indices into NestInputs::blanks
  int copies = 0;
};

std::string folder_name(double thickness, const std::string& material) {
  std::string name = thickness > 0 ? fmt::format("{:g}mm", thickness) : "unknown-thickness";
  if (!material.empty()) {
    name += '-';
    for (const char c : material)
      name += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' ? c : '_';
  }
  return name;
}

std::vector<Group> groups_of(const NestInputs& inputs) {
  std::map<std::pair<double, std::string>, Group> by_key;
  for (size_t i = 0; i < inputs.blanks.size(); ++i) {
    const NestBlank& b = inputs.blanks[i];
    Group& g = by_key[{b.thickness, b.material}];
    g.thickness = b.thickness;
    g.material = b.material;
    g.blanks.push_back(static_cast<int>(i));
    g.copies += b.quantity;
  }
  std::vector<Group> groups;
  for (auto& [key, g] : by_key) {
    g.folder = folder_name(g.thickness, g.material);
    g.title = (g.thickness > 0 ? fmt::format("{:g} mm", g.thickness) : "thickness not known") +
              (g.material.empty() ? "" : " " + g.material);
    groups.push_back(std::move(g));
  }
  return groups;
}

// How far a bend at `deg` turned by `turn` lies from across the sheet's length, degrees.
double off_across(double deg, double turn) {
  const double a = std::fmod(std::fmod(deg + turn, 180.0) + 180.0, 180.0);
  return std::abs(a - 90.0);
}

// The turns the blank may take: the options', kept to those along the grain and those that lay
// its bends across it, as asked.
std::vector<double> turns_of(const NestBlank& blank, const NestRunOptions& options,
                             std::vector<std::string>& warnings) {
  std::vector<double> turns = options.rotations;
  const bool grain = options.grain || options.bend_across_grain;
  if (grain && !blank.grain_known)
    warnings.push_back(fmt::format(
        "{}: its rolling direction is not known (flatten it with --orient direction): the X "
        "axis of its DXF is taken as the grain",
        blank.part));
  if (options.grain) {
    std::erase_if(turns, [](double r) { return std::fmod(r, 180.0) != 0.0; });
    if (turns.empty()) turns = {0.0};
  }
  if (options.bend_across_grain && !blank.bend_deg.empty()) {
    const auto worst = [&](double turn) {
      double most = 0.0;
      for (double d : blank.bend_deg) most = std::max(most, off_across(d, turn));
      return most;
    };
    double least = INFINITY;
    for (double r : turns) least = std::min(least, worst(r));
    if (least > options.bend_tolerance_deg)
      warnings.push_back(fmt::format(
          "{}: no allowed turn lays all its bend lines within {:g} degrees of across the grain; "
          "the best turns lay them within {:.1f}",
          blank.part, options.bend_tolerance_deg, least));
    const double keep = std::max(least, options.bend_tolerance_deg);
    std::erase_if(turns, [&](double r) { return worst(r) > keep; });
  }
  return turns;
}

double distance_to_rings(const Vector2d& p, const Shape& shape) {
  double least = INFINITY;
  const auto ring_distance = [&](const Ring& ring) {
    for (size_t k = 0; k < ring.size(); ++k)
      least = std::min(least, distance_to_segment(p, ring[k], ring[(k + 1) % ring.size()]));
  };
  ring_distance(shape.outer);
  for (const Ring& hole : shape.holes) ring_distance(hole);
  return least;
}

bool in_material(const Vector2d& p, const Shape& shape) {
  if (!inside(p, shape.outer)) return false;
  return std::none_of(shape.holes.begin(), shape.holes.end(),
                      [&](const Ring& h) { return inside(p, h); });
}

// A part's name on the sheet: where its centre goes (in the part's DXF frame, moved with it)
// and how high; height 0 for none.
struct Label {
  Vector2d at = Vector2d::Zero();
  double height = 0.0;
};

// Where the part's name goes: the point of a grid over the part farthest inside its material,
// and a height that keeps the name there.
Label label_of(const Shape& shape, const std::string& name) {
  const Box2 box = bounding_box(shape.outer);
  constexpr int kSteps = 24;
  Vector2d best = 0.5 * (box.lo + box.hi);
  double room = 0.0;
  for (int i = 1; i < kSteps; ++i)
    for (int j = 1; j < kSteps; ++j) {
      const Vector2d p = box.lo + (box.hi - box.lo).cwiseProduct(Vector2d(i, j) / kSteps);
      if (!in_material(p, shape)) continue;
      const double d = distance_to_rings(p, shape);
      if (d > room) room = d, best = p;
    }
  const double chars = std::max<double>(1.0, static_cast<double>(name.size()));
  const double height = std::clamp(std::min(room, 2.0 * room / (0.7 * chars)), 0.0, 25.0);
  return {best, height};
}

Contour rectangle(double length, double width) {
  Contour c;
  c.points = {{0, 0}, {length, 0}, {length, width}, {0, width}};
  c.bulges.assign(4, 0.0);
  return c;
}

// One copy where it goes, in the sheet's frame, the DXF's own transform.
struct Copy {
  int blank = 0, instance = 0, sheet = 0;
  double rotation_deg = 0.0;
  Vector2d offset;  // of the blank's DXF frame
};

struct GroupNest {
  std::vector<StockSheet> sheets;  // per sheet its size
  std::vector<Copy> copies;
  std::map<int, int> unplaced;  // blank -> copies
};

// Whether `file` (relative to the output folder) is a name run_nest writes: <folder>/sheet-<n>.dxf
// or <folder>/nest.svg, never anything above the output folder.
bool is_nest_file(const std::string& file) {
  const fs::path path(file);
  if (path.is_absolute() || std::distance(path.begin(), path.end()) != 2) return false;
  if (*path.begin() == ".." || *path.begin() == ".") return false;
  const std::string name = path.filename().string();
  if (name == kGroupPicture) return true;
  return name.size() > 10 && name.starts_with("sheet-") && name.ends_with(".dxf") &&
         std::all_of(name.begin() + 6, name.end() - 4,
                     [](unsigned char ch) { return std::isdigit(ch) != 0; });
}

// The files an earlier run listed in `outdir`/nest.json, relative to outdir.
std::set<std::string> earlier_files(const fs::path& outdir) {
  std::set<std::string> files;
  std::ifstream in(outdir / kNestReport);
  if (!in) return files;
  const json old = json::parse(in, nullptr, false);
  if (!old.is_object() || !old.contains("groups") || !old["groups"].is_array()) return files;
  for (const json& g : old["groups"]) {
    if (!g.is_object()) continue;
    const auto add = [&](const json& file) {
      if (file.is_string() && is_nest_file(file.get<std::string>())) files.insert(file);
    };
    if (g.contains("picture")) add(g["picture"]);
    if (!g.contains("sheets") || !g["sheets"].is_array()) continue;
    for (const json& s : g["sheets"])
      if (s.is_object() && s.contains("file")) add(s["file"]);
  }
  return files;
}

// The group nested, each copy's transform of its blank's own DXF, checked exactly: its items
// are the blanks' shapes moved to their boxes' corners, so every item sits near its origin.
GroupNest nest_group(const Group& g, const NestInputs& inputs, const NestRunOptions& options,
                     double seconds, std::vector<std::string>& warnings) {
  // The arcs' chords lie up to the chord tolerance inside a convex arc: the spacing and the
  // margin grow by it, so the true contours keep them.
  const double spacing = options.spacing + 2.0 * inputs.chord_tolerance;
  const double margin = options.margin + inputs.chord_tolerance;
  // Each blank's shape moved to its box's corner, so every item sits near its origin.
  std::vector<StripItem> items;
  std::vector<Vector2d> corner;
  for (int b : g.blanks) {
    const NestBlank& blank = inputs.blanks[static_cast<size_t>(b)];
    const Box2 box = bounding_box(blank.shape.outer);
    StripItem item;
    item.id = b;
    item.shape = placed(blank.shape, 0.0, -box.lo);
    item.demand = blank.quantity;
    item.rotations_deg = turns_of(blank, options, warnings);
    items.push_back(std::move(item));
    corner.push_back(box.lo);
  }
  StripNestOptions search;
  search.time_limit_seconds = seconds;
  search.spacing = spacing;
  search.in_holes = options.in_holes;
  search.two_threads = options.two_threads;
  if (options.progress)
    search.progress = [&](const StripProgress& p) {
      options.progress(options.strip_width > 0
                           ? fmt::format("{}: strip {:.0f} mm long, {:.1f} % ({:.0f} s)", g.title,
                                         p.length, 100.0 * p.density, p.seconds)
                           : fmt::format("{}: {} sheet{}, {:.1f} % ({:.0f} s)", g.title, p.sheets,
                                         p.sheets == 1 ? "" : "s", 100.0 * p.density, p.seconds));
    };
  GroupNest out;
  std::vector<std::string> faults;
  std::vector<std::pair<int, Vector2d>> where;  // per placement: sheet, offset of the item
  std::vector<std::pair<int, double>> what;     // per placement: item, rotation
  if (options.strip_width > 0) {
    // A copy the strip cannot take at any turn is left out, as on sheets.
    StripProblem strip;
    strip.width = options.strip_width - 2.0 * margin;
    std::vector<int> item_of;
    for (size_t i = 0; i < items.size(); ++i) {
      const bool fits =
          std::any_of(items[i].rotations_deg.begin(), items[i].rotations_deg.end(), [&](double r) {
            const Box2 box = bounding_box(placed(items[i].shape, r, Vector2d::Zero()).outer);
            return box.hi.y() - box.lo.y() <= strip.width;
          });
      if (!fits) {
        out.unplaced[items[i].id] += items[i].demand;
        continue;
      }
      item_of.push_back(static_cast<int>(i));
      strip.items.push_back(items[i]);
    }
    const StripNest nest = nest_strip(strip, search);
    faults = strip_nest_faults(strip, nest, options.spacing);
    out.sheets.push_back({nest.length + 2.0 * margin, options.strip_width});
    for (const Placement& p : nest.placements) {
      what.emplace_back(item_of[static_cast<size_t>(p.item)], p.rotation_deg);
      where.emplace_back(0, p.offset + Vector2d(margin, margin));
    }
  } else {
    SheetProblem problem{items, options.sheets, margin};
    const SheetNest nest = nest_sheets(problem, search);
    faults = sheet_nest_faults(problem, nest, options.spacing);
    for (int s : nest.sheets) out.sheets.push_back(options.sheets[static_cast<size_t>(s)]);
    for (const SheetPlacement& p : nest.placements) {
      what.emplace_back(p.item, p.rotation_deg);
      where.emplace_back(p.sheet, p.offset);
    }
    for (int item : nest.unplaced) ++out.unplaced[items[static_cast<size_t>(item)].id];
  }
  if (!faults.empty())
    throw Error(
        fmt::format("the nest of {} failed its exact check ({}); nothing was written: "
                    "please report it with the inputs",
                    g.title, faults.front()));
  std::map<int, int> instances;
  for (size_t k = 0; k < what.size(); ++k) {
    const auto [item, turn] = what[k];
    const int blank = items[static_cast<size_t>(item)].id;
    // Placed: turned(p - corner, r) + t = turned(p, r) + (t - turned(corner, r)).
    const Vector2d offset = where[k].second - turned(corner[static_cast<size_t>(item)], turn);
    out.copies.push_back({blank, ++instances[blank], where[k].first, turn, offset});
  }
  return out;
}

// Writes sheet `s` of the nest to `outdir`/`file` (its outline, its copies' contours on their
// own layers, with `bend_lines` their other entities, their names) and adds its copies to
// `placements`, as nest.json lists them. Returns its picture.
NestViewSheet write_sheet(const fs::path& outdir, const std::string& file, int s,
                          const GroupNest& nest, const NestInputs& inputs,
                          const std::vector<Label>& labels, bool bend_lines, json& placements) {
  const StockSheet& size = nest.sheets[static_cast<size_t>(s)];
  const Layer notes = blankflat_layers()[LayerRole::notes];
  Drawing sheet;
  sheet.layers.push_back({kSheetLayer, kSheetColour, LineStyle::continuous});
  sheet.layers.push_back({notes.name, notes.colour, LineStyle::continuous});
  DrawingEntity outline;
  outline.curve = rectangle(size.length, size.width);
  sheet.entities.push_back(outline);
  NestViewSheet picture;
  picture.length = size.length;
  picture.width = size.width;
  double area = 0.0;
  for (const Copy& c : nest.copies) {
    if (c.sheet != s) continue;
    const NestBlank& blank = inputs.blanks[static_cast<size_t>(c.blank)];
    append(sheet, moved(blank.cut, c.rotation_deg, c.offset));
    if (bend_lines) append(sheet, moved(blank.marks, c.rotation_deg, c.offset));
    const Shape shape = placed(blank.shape, c.rotation_deg, c.offset);
    const double height = labels[static_cast<size_t>(c.blank)].height;
    const Vector2d at = turned(labels[static_cast<size_t>(c.blank)].at, c.rotation_deg) + c.offset;
    if (height > 0) {
      DrawingEntity name;
      name.kind = DrawingEntity::Kind::text;
      name.layer = find_layer(sheet, notes.name);
      name.at = at - Vector2d(0.0, 0.35 * height);
      name.height = height;
      name.centred = true;
      name.text = dxf_text(blank.part);
      sheet.entities.push_back(std::move(name));
    }
    area += shape_area(shape);
    picture.used_length = std::max(picture.used_length, bounding_box(shape.outer).hi.x());
    NestViewPart part{{shape.outer}, blank.part, at, height};
    for (const Ring& hole : shape.holes) part.rings.push_back(hole);
    picture.parts.push_back(std::move(part));
    placements.push_back({{"part", blank.part},
                          {"piece", blank.piece},
                          {"instance", c.instance},
                          {"dxf", blank.dxf.string()},
                          {"sheet", c.sheet + 1},
                          {"rotation_deg", c.rotation_deg},
                          {"x", c.offset.x()},
                          {"y", c.offset.y()}});
  }
  write_dxf(outdir / file, sheet, DxfVersion::r2000);
  picture.file = file;
  picture.utilisation = area / (size.length * size.width);
  return picture;
}

// Writes the group's sheets and picture under `outdir`, adding them to `written`, its line and
// its blanks left out to `result`, its picture to `view`. Returns its object in nest.json.
json write_group(const Group& g, const GroupNest& nest, const NestInputs& inputs,
                 const std::vector<Label>& labels, const NestRunOptions& options,
                 const fs::path& outdir, NestRunResult& result, std::set<std::string>& written,
                 NestViewGroup& view) {
  const fs::path folder = outdir / g.folder;
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec)
    throw Error(fmt::format("cannot make the folder {}: {}", folder.string(), ec.message()),
                ErrorCode::write_failed);
  view.title = g.title;
  view.folder = g.folder;
  json sheets = json::array(), placements = json::array(), unplaced = json::array();
  for (size_t s = 0; s < nest.sheets.size(); ++s) {
    const std::string file = fmt::format("{}/sheet-{}.dxf", g.folder, s + 1);
    NestViewSheet picture = write_sheet(outdir, file, static_cast<int>(s), nest, inputs, labels,
                                        options.bend_lines, placements);
    written.insert(file);
    view.part_area += picture.utilisation * picture.length * picture.width;
    view.sheet_area += picture.length * picture.width;
    view.copies += static_cast<int>(picture.parts.size());
    sheets.push_back({{"file", file},
                      {"length_mm", picture.length},
                      {"width_mm", picture.width},
                      {"used_length_mm", picture.used_length},
                      {"utilisation_percent", 100.0 * picture.utilisation},
                      {"copies", picture.parts.size()}});
    view.sheets.push_back(std::move(picture));
  }
  for (const auto& [b, count] : nest.unplaced) {
    const NestBlank& blank = inputs.blanks[static_cast<size_t>(b)];
    const std::string reason = options.strip_width > 0
                                   ? "wider than the strip at every allowed turn"
                                   : "larger than every sheet at every allowed turn";
    unplaced.push_back(
        {{"part", blank.part}, {"piece", blank.piece}, {"copies", count}, {"reason", reason}});
    result.unplaced.push_back(fmt::format("{} ({}, piece {}) x{}: {}: not nested", blank.part,
                                          blank.dxf.string(), blank.piece, count, reason));
    view.unplaced += count;
  }
  std::map<std::pair<double, double>, int> bill;
  for (const StockSheet& s : nest.sheets) ++bill[{s.length, s.width}];
  json bill_json = json::array();
  std::string bill_text;
  for (const auto& [size, count] : bill) {
    bill_json.push_back({{"length_mm", size.first}, {"width_mm", size.second}, {"count", count}});
    bill_text += fmt::format("{}{} x {:g}x{:g}", bill_text.empty() ? "" : ", ", count, size.first,
                             size.second);
  }
  const std::string picture = g.folder + "/" + kGroupPicture;
  write_nest_svg(outdir / picture, view);
  written.insert(picture);
  const double utilisation = view.sheet_area > 0 ? 100.0 * view.part_area / view.sheet_area : 0;
  json stock = options.strip_width > 0 ? json{{"strip_width_mm", options.strip_width}}
                                       : json{{"sheets", json::array()}};
  if (options.strip_width <= 0)
    for (const StockSheet& s : options.sheets)
      stock["sheets"].push_back({{"length_mm", s.length}, {"width_mm", s.width}});
  json group = {{"folder", g.folder},
                {"thickness_mm", g.thickness > 0 ? json(g.thickness) : json(nullptr)},
                {"material", g.material.empty() ? json(nullptr) : json(g.material)},
                {"stock", stock},
                {"picture", picture},
                {"sheets", sheets},
                {"bill", bill_json},
                {"placements", placements},
                {"unplaced", unplaced},
                {"part_area_mm2", view.part_area},
                {"sheet_area_mm2", view.sheet_area},
                {"utilisation_percent", utilisation}};
  result.lines.push_back(fmt::format("{}: {} copies on {} ({:.1f} %) -> {}", g.title, view.copies,
                                     bill_text.empty() ? "no sheet" : bill_text, utilisation,
                                     folder.string()));
  return group;
}

}  // namespace

void check_nest_run_options(const NestRunOptions& o) {
  const auto finite_at_least = [](double v, double least) {
    return std::isfinite(v) && v >= least;
  };
  if (o.strip_width > 0) {
    if (!std::isfinite(o.strip_width))
      throw Error("the strip width must be a number above 0", ErrorCode::bad_option);
  } else if (o.sheets.empty()) {
    throw Error("no sheet size is given: give --sheet LENGTHxWIDTH or --strip WIDTH",
                ErrorCode::bad_option);
  }
  if (!(o.strip_width >= 0)) throw Error("the strip width must be above 0", ErrorCode::bad_option);
  if (!finite_at_least(o.spacing, 0.0))
    throw Error("the spacing must be 0 mm or more", ErrorCode::bad_option);
  if (!finite_at_least(o.margin, 0.0))
    throw Error("the margin must be 0 mm or more", ErrorCode::bad_option);
  if (!finite_at_least(o.time_limit_seconds, 0.0))
    throw Error("the time limit must be 0 s or more", ErrorCode::bad_option);
  if (o.rotations.empty())
    throw Error("no rotation is allowed: give at least one, such as 0", ErrorCode::bad_option);
  if (!(o.bend_tolerance_deg >= 0 && o.bend_tolerance_deg <= 90))
    throw Error("the bend tolerance must be between 0 and 90 degrees", ErrorCode::bad_option);
  std::vector<StockSheet> sizes = o.sheets;
  if (o.strip_width > 0) sizes = {{INFINITY, o.strip_width}};
  for (const StockSheet& s : sizes) {
    if (!(s.length > 0) || !(s.width > 0) || std::isnan(s.length) || !std::isfinite(s.width))
      throw Error("a sheet's length and width must be above 0 mm", ErrorCode::bad_option);
    const double room = std::min(s.length, s.width) - 2.0 * o.margin;
    if (room <= 0)
      throw Error(fmt::format("the margin of {:g} mm leaves a {:g} mm side no room for parts",
                              o.margin, std::min(s.length, s.width)),
                  ErrorCode::bad_option);
    if (o.spacing >= room)
      throw Error(fmt::format("the spacing of {:g} mm is not below the {:g} mm a sheet has "
                              "inside its margins: no two parts fit side by side",
                              o.spacing, room),
                  ErrorCode::bad_option);
  }
}

NestRunResult run_nest(const NestInputs& inputs, const fs::path& outdir,
                       const NestRunOptions& options) {
  check_nest_run_options(options);
  NestRunResult result;
  std::vector<std::string> warnings = inputs.warnings;
  const std::vector<Group> groups = groups_of(inputs);
  int all_copies = 0;
  for (const Group& g : groups) all_copies += g.copies;
  std::vector<GroupNest> nests;
  for (const Group& g : groups)
    nests.push_back(nest_group(g, inputs, options,
                               options.time_limit_seconds * g.copies / std::max(all_copies, 1),
                               warnings));

  // Everything is nested and checked: now the files.
  const std::set<std::string> earlier = earlier_files(outdir);
  std::set<std::string> written;
  json report_groups = json::array();
  std::vector<NestViewGroup> views;
  // Each blank's name placed once; its copies move it with them.
  std::vector<Label> labels;
  for (const NestBlank& blank : inputs.blanks) labels.push_back(label_of(blank.shape, blank.part));
  for (size_t g = 0; g < groups.size(); ++g) {
    views.emplace_back();
    report_groups.push_back(write_group(groups[g], nests[g], inputs, labels, options, outdir,
                                        result, written, views.back()));
  }
  write_nest_page(outdir / kNestPage, views, warnings);
  json rotations = json::array();
  for (double r : options.rotations) rotations.push_back(r);
  result.report = {{"units", "mm"},
                   {"settings",
                    {{"spacing_mm", options.spacing},
                     {"margin_mm", options.margin},
                     {"rotations_deg", rotations},
                     {"grain", options.grain},
                     {"bend_across_grain", options.bend_across_grain},
                     {"bend_tolerance_deg", options.bend_tolerance_deg},
                     {"in_holes", options.in_holes},
                     {"bend_lines", options.bend_lines},
                     {"time_limit_seconds", options.time_limit_seconds},
                     {"chord_tolerance_mm", inputs.chord_tolerance}}},
                   {"groups", report_groups},
                   {"warnings", warnings}};
  write_file_atomically(outdir / kNestReport,
                        [&](std::ostream& out) { out << result.report.dump(2) << '\n'; });
  for (const std::string& file : earlier)
    if (!written.count(file)) {
      std::error_code ec;
      fs::remove(outdir / file, ec);
    }
  return result;
}

}  // namespace blankflat::app
