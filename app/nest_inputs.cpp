#include "nest_inputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "core/error.hpp"
#include "export/cut_loops.hpp"
#include "export/dxf_read.hpp"

namespace blankflat::app {

namespace fs = std::filesystem;
using Eigen::Vector2d;
using nlohmann::json;

namespace {

// What a part's report says about its blank.
struct PartFacts {
  std::string name;
  int quantity = 1;
  double thickness = 0.0;
  std::string material;
  bool grain_known = false;
};

// The report written beside `dxf` (<stem>.json with a `blank`), or null.
json report_beside(const fs::path& dxf) {
  fs::path report = dxf;
  report.replace_extension(".json");
  std::error_code ec;
  if (!fs::is_regular_file(report, ec)) return nullptr;
  std::ifstream in(report);
  json j = json::parse(in, nullptr, false);
  if (!j.is_object() || !j.contains("blank") || !j.contains("input")) return nullptr;
  return j;
}

PartFacts facts_of(const json& report, const fs::path& dxf) {
  PartFacts facts;
  facts.name = dxf.stem().string();
  if (report.is_null()) return facts;
  const json part = report.value("part", json::object());
  if (part.is_object()) {
    if (part.contains("name") && part["name"].is_string()) facts.name = part["name"];
    if (part.contains("quantity") && part["quantity"].is_number_integer())
      facts.quantity = std::max(1, part["quantity"].get<int>());
    if (part.contains("material") && part["material"].is_string())
      facts.material = part["material"];
  }
  const json sheet = report.value("sheet", json::object());
  if (sheet.is_object() && sheet.contains("thickness_mm") && sheet["thickness_mm"].is_number())
    facts.thickness = sheet["thickness_mm"];
  const json settings = report.value("settings", json::object());
  if (settings.is_object()) facts.grain_known = settings.value("orientation", "") == "direction";
  return facts;
}

// A point standing for where the entity lies: a line's middle, a circle's centre, a text's
// insertion point, a curve's first point.
Vector2d anchor_of(const DrawingEntity& entity) {
  if (entity.kind == DrawingEntity::Kind::text) return entity.at;
  if (entity.curve.is_circle) return entity.curve.centre;
  if (entity.kind == DrawingEntity::Kind::line)
    return 0.5 * (entity.curve.points.front() + entity.curve.points.back());
  return entity.curve.points.front();
}

// The blanks one DXF draws.
std::vector<NestBlank> blanks_of(const Drawing& drawing, const fs::path& dxf,
                                 const PartFacts& facts, const NestInputOptions& options) {
  const std::vector<CutLoop> loops = cut_loops(drawing, options.join_tolerance);
  const size_t n = loops.size();
  std::vector<Ring> rings(n);
  std::vector<double> area(n);
  for (size_t i = 0; i < n; ++i) {
    rings[i] = tessellate(loops[i].contour, options.chord_tolerance);
    area[i] = std::abs(ring_area(rings[i]));
  }
  // Each contour's parent: the smallest contour around it.
  std::vector<int> parent(n, -1);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j)
      if (j != i && area[j] > area[i] && inside(rings[i].front(), rings[j]) &&
          (parent[i] < 0 || area[j] < area[static_cast<size_t>(parent[i])]))
        parent[i] = static_cast<int>(j);
  std::vector<int> depth(n, 0);
  for (size_t i = 0; i < n; ++i)
    for (int p = parent[i]; p >= 0; p = parent[static_cast<size_t>(p)]) ++depth[i];

  std::vector<NestBlank> blanks;
  std::vector<int> blank_of(n, -1);  // per outer contour, its blank
  std::vector<int> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = static_cast<int>(i);
  // Larger blanks first, so pieces are numbered alike however the file orders its entities.
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return area[a] > area[b]; });
  Drawing frame{drawing.layers, {}};
  for (int i : order) {
    if (depth[i] % 2 != 0) continue;
    NestBlank blank;
    blank.part = facts.name;
    blank.dxf = dxf;
    blank.piece = static_cast<int>(blanks.size());
    blank.quantity = facts.quantity;
    blank.thickness = facts.thickness;
    blank.material = facts.material;
    blank.grain_known = facts.grain_known;
    blank.shape.outer = rings[i];
    if (ring_area(blank.shape.outer) < 0)
      std::reverse(blank.shape.outer.begin(), blank.shape.outer.end());
    blank.cut = frame;
    blank.marks = frame;
    blank_of[i] = static_cast<int>(blanks.size());
    blanks.push_back(std::move(blank));
  }
  const auto add_loop = [&](NestBlank& blank, const CutLoop& loop) {
    DrawingEntity entity;
    entity.layer = loop.layer;
    entity.style = LineStyle::by_layer;
    entity.colour = loop.colour;
    entity.curve = loop.contour;
    blank.cut.entities.push_back(std::move(entity));
  };
  for (int i : order) {
    if (blank_of[i] >= 0) {
      add_loop(blanks[blank_of[i]], loops[i]);
    } else if (parent[i] >= 0 && blank_of[parent[i]] >= 0) {
      NestBlank& blank = blanks[blank_of[parent[i]]];
      Ring hole = rings[i];
      if (ring_area(hole) > 0) std::reverse(hole.begin(), hole.end());
      blank.shape.holes.push_back(std::move(hole));
      add_loop(blank, loops[i]);
    }
  }
  // The other entities go with the innermost blank around them; outside every blank, nowhere.
  std::vector<bool> in_loop(drawing.entities.size(), false);
  for (const CutLoop& loop : loops)
    for (int e : loop.entities) in_loop[static_cast<size_t>(e)] = true;
  for (size_t e = 0; e < drawing.entities.size(); ++e) {
    if (in_loop[e]) continue;
    const DrawingEntity& entity = drawing.entities[e];
    const Vector2d at = anchor_of(entity);
    int best = -1;
    for (int i : order)
      if (blank_of[i] >= 0 && inside(at, rings[i]) && (best < 0 || area[i] < area[best])) best = i;
    if (best < 0) continue;
    NestBlank& blank = blanks[blank_of[best]];
    blank.marks.entities.push_back(entity);
    if (entity.kind == DrawingEntity::Kind::line &&
        style_of(drawing, entity) == LineStyle::center) {
      const Vector2d d = entity.curve.points.back() - entity.curve.points.front();
      if (d.norm() > 0) {
        double deg = std::atan2(d.y(), d.x()) * 180.0 / std::numbers::pi;
        if (deg < 0) deg += 180.0;
        if (deg >= 180.0) deg -= 180.0;
        blank.bend_deg.push_back(deg);
      }
    }
  }
  return blanks;
}

void read_dxf_blanks(const fs::path& dxf, const PartFacts& facts, const NestInputOptions& options,
                     NestInputs& out) {
  const DxfRead read = read_dxf(dxf);
  for (const std::string& skipped : read.skipped)
    out.warnings.push_back(
        fmt::format("{}: {} skipped (not nested, not drawn)", dxf.string(), skipped));
  std::vector<NestBlank> blanks = blanks_of(read.drawing, dxf, facts, options);
  if (blanks.empty())
    throw Error(fmt::format("{}: no closed outline: its continuous lines, arcs and polylines "
                            "close no contour within {} mm; draw the blank's outline closed",
                            dxf.string(), options.join_tolerance),
                ErrorCode::unreadable);
  for (NestBlank& blank : blanks) out.blanks.push_back(std::move(blank));
}

}  // namespace

NestInputs read_nest_inputs(const std::vector<fs::path>& inputs, const NestInputOptions& options) {
  if (options.quantity < 1) throw Error("the quantity must be 1 or more", ErrorCode::bad_option);
  if (!(options.thickness >= 0) || !std::isfinite(options.thickness))
    throw Error("the thickness must be 0 (not known) or more", ErrorCode::bad_option);
  if (!(options.join_tolerance > 0) || !(options.chord_tolerance > 0))
    throw Error("the nest's tolerances must be above 0", ErrorCode::bad_option);
  NestInputs out;
  out.chord_tolerance = options.chord_tolerance;
  for (const fs::path& input : inputs) {
    std::error_code ec;
    if (fs::is_directory(input, ec)) {
      std::vector<fs::path> dxfs;
      for (auto it = fs::recursive_directory_iterator(
               input, fs::directory_options::skip_permission_denied, ec);
           !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
        if (it->is_regular_file(ec) && it->path().extension() == ".dxf") dxfs.push_back(it->path());
      std::sort(dxfs.begin(), dxfs.end());
      const size_t before = out.blanks.size();
      for (const fs::path& dxf : dxfs) {
        const json report = report_beside(dxf);
        if (report.is_null()) continue;  // not a blank of ours: a nest's sheet, say
        PartFacts facts = facts_of(report, dxf);
        facts.quantity *= options.quantity;
        read_dxf_blanks(dxf, facts, options, out);
      }
      if (out.blanks.size() == before)
        throw Error(fmt::format("{}: no blanks found: give the output folders of flatten or "
                                "batch (a part's DXF beside its report), or DXF files",
                                input.string()),
                    ErrorCode::unreadable);
      continue;
    }
    if (!fs::exists(input, ec))
      throw Error(fmt::format("{}: no such file or folder", input.string()), ErrorCode::unreadable);
    std::string extension = input.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (extension != ".dxf")
      throw Error(fmt::format("{}: nest takes DXF files and the output folders of flatten and "
                              "batch; flatten a STEP or IGES part first",
                              input.string()),
                  ErrorCode::unreadable);
    PartFacts facts = facts_of(report_beside(input), input);
    facts.quantity = options.quantity;
    if (options.thickness > 0) facts.thickness = options.thickness;
    read_dxf_blanks(input, facts, options, out);
  }
  return out;
}

}  // namespace blankflat::app
