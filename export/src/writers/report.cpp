#include "export/report.hpp"

#include <fmt/format.h>

#include <ostream>

#include "core/atomic_file.hpp"
#include "export/bend_lines.hpp"
#include "export/countersinks.hpp"
#include "export/fld.hpp"
#include "export/forms.hpp"
#include "forming/figures.hpp"
#include "mesh/topology.hpp"

namespace blankflat {

using Eigen::Vector2d;

BlankFigures measure_blanks(const std::vector<Blank>& blanks, double tolerance) {
  BlankFigures fig;
  Vector2d lo = Vector2d::Constant(INFINITY);
  Vector2d hi = Vector2d::Constant(-INFINITY);
  std::vector<Vector2d> outline;
  auto count = [&fig](const Contour& c) {
    if (c.is_circle) {
      ++fig.circles;
      return;
    }
    for (double b : c.bulges) ++(b == 0.0 ? fig.lines : fig.arcs);
  };
  for (const Blank& b : blanks) {
    ++fig.outer_contours;
    fig.closed_corners += b.closed_corners;
    fig.area_mm2 += signed_area(b.outer);
    fig.perimeter_mm += length(b.outer);
    fig.cut_length_mm += length(b.outer);
    count(b.outer);
    const auto [l, h] = bounding_box(b.outer);
    lo = lo.cwiseMin(l);
    hi = hi.cwiseMax(h);
    const std::vector<Vector2d> points = tessellate(b.outer, tolerance / 10.0);
    outline.insert(outline.end(), points.begin(), points.end());
    for (const Contour& c : b.holes) {
      ++fig.inner_contours;
      fig.area_mm2 += signed_area(c);  // negative: holes run clockwise
      fig.cut_length_mm += length(c);
      count(c);
    }
  }
  if (!blanks.empty()) fig.bbox_mm = hi - lo;
  fig.min_rect = min_area_rectangle(outline);
  return fig;
}

namespace {

nlohmann::json figures_json(const BlankFigures& f) {
  return {{"area_mm2", f.area_mm2},
          {"perimeter_mm", f.perimeter_mm},
          {"cut_length_mm", f.cut_length_mm},
          {"bbox_mm", {f.bbox_mm.x(), f.bbox_mm.y()}},
          {"min_rect_mm", {f.min_rect.width, f.min_rect.height}},
          {"outer_contours", f.outer_contours},
          {"inner_contours", f.inner_contours},
          {"closed_corners", f.closed_corners},
          {"lines", f.lines},
          {"arcs", f.arcs},
          {"circles", f.circles}};
}

using nlohmann::json;

json or_null(bool known, double value) { return known ? json(value) : json(nullptr); }

json bend_json(const SheetBend& bend, const BendLine* line, int blank, double thickness) {
  const BendFigures figures = bend_figures(bend, thickness);
  double length = 0.0;
  json pieces = json::array();
  if (line != nullptr) {
    for (const auto& [from, to] : drawn_pieces(*line)) {
      length += (to - from).norm();
      pieces.push_back({{from.x(), from.y()}, {to.x(), to.y()}});
    }
  }
  return {{"blank", line != nullptr ? json(blank) : json(nullptr)},
          {"faces", {bend.face}},
          {"shape", bend.shape},
          {"angle_deg", bend.angle_deg},
          {"inner_radius_mm", bend.inner_radius},
          {"direction", line == nullptr ? json(nullptr) : json(line->up ? "up" : "down")},
          {"k_factor", bend.k_factor},
          {"allowance_mm", figures.allowance_mm},
          {"deduction_mm",
           or_null(figures.deduction_mm.has_value(), figures.deduction_mm.value_or(0.0))},
          {"length_mm", or_null(line != nullptr, length)},
          {"line", line == nullptr
                       ? json(nullptr)
                       : json{{line->start.x(), line->start.y()}, {line->end.x(), line->end.y()}}},
          {"pieces", line == nullptr ? json(nullptr) : pieces}};
}

}  // namespace

namespace {

// The hole fillers: their triangles, and the holes they fill (their components).
struct Fillers {
  int triangles = 0;
  int holes = 0;
};

Fillers count_fillers(const TriMesh& mesh) {
  TriMesh filler;
  filler.V = mesh.V;
  std::vector<int> filler_rows;
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    if (is_filler(mesh, t)) filler_rows.push_back(t);
  }
  filler.F.resize(static_cast<Eigen::Index>(filler_rows.size()), 3);
  for (size_t i = 0; i < filler_rows.size(); ++i)
    filler.F.row(static_cast<Eigen::Index>(i)) = mesh.F.row(filler_rows[i]);
  Fillers fillers;
  fillers.triangles = static_cast<int>(filler_rows.size());
  if (!filler_rows.empty()) triangle_components(filler, &fillers.holes);
  return fillers;
}

// The caller's warnings, the flattening's, then each blank's (named when there are several).
std::vector<std::string> report_warnings(const FlatResult& flat, const std::vector<Blank>& blanks,
                                         const ReportInfo& info) {
  std::vector<std::string> warnings = info.warnings;
  if (!flat.converged) {
    warnings.push_back(
        fmt::format("the flattening did not reach equilibrium in {} iterations; the blank is "
                    "usable but its strain figures are not final",
                    flat.iterations));
  }
  if (flat.distortion.flipped_triangles > 0) {
    warnings.push_back(
        fmt::format("{} flat triangles are flipped; the blank outline may be wrong near them",
                    flat.distortion.flipped_triangles));
  }
  for (size_t b = 0; b < blanks.size(); ++b) {
    for (const std::string& w : blanks[b].warnings) {
      warnings.push_back(blanks.size() > 1 ? fmt::format("blank {}: {}", b, w) : w);
    }
  }
  return warnings;
}

json per_blank_json(const std::vector<Blank>& blanks, double tolerance) {
  json per_blank = json::array();
  for (const Blank& blank : blanks) {
    per_blank.push_back(figures_json(measure_blanks({blank}, tolerance)));
    per_blank.back()["bend_count"] = blank.bend_lines.size();
  }
  return per_blank;
}

// The part's bends: those drawn, blank by blank, then those no blank shows.
json bends_json(const std::vector<Blank>& blanks, const ReportInfo& info) {
  json bends = json::array();
  std::vector<char> drawn(info.bends.size(), 0);
  for (size_t b = 0; b < blanks.size(); ++b) {
    for (const BendLine& line : blanks[b].bend_lines) {
      bends.push_back(bend_json(info.bends.at(static_cast<size_t>(line.bends.front())), &line,
                                static_cast<int>(b), info.thickness));
      bends.back()["faces"] = line.faces;
      for (int i : line.bends) drawn.at(static_cast<size_t>(i)) = 1;
    }
  }
  for (size_t i = 0; i < info.bends.size(); ++i) {
    if (!drawn[i]) bends.push_back(bend_json(info.bends[i], nullptr, -1, info.thickness));
  }
  return bends;
}

// The part's countersinks, each with the blank and the place its mark has, if any.
json countersinks_json(const std::vector<Blank>& blanks, const ReportInfo& info) {
  json countersinks = json::array();
  for (const Countersink& c : info.countersinks) {
    countersinks.push_back({{"blank", nullptr},
                            {"centre_mm", nullptr},
                            {"face", c.face},
                            {"kind", c.angle_deg > 0.0 ? "countersink" : "counterbore"},
                            {"cut_diameter_mm", c.cut_diameter},
                            {"diameter_mm", c.diameter},
                            {"angle_deg", or_null(c.angle_deg > 0.0, c.angle_deg)},
                            {"side", c.side},
                            {"label", countersink_label(c)}});
  }
  for (size_t b = 0; b < blanks.size(); ++b) {
    for (const CountersinkMark& mark : blanks[b].countersinks) {
      json& entry = countersinks.at(static_cast<size_t>(mark.countersink));
      entry["blank"] = b;
      entry["centre_mm"] = {mark.centre.x(), mark.centre.y()};
    }
  }
  return countersinks;
}

// The part's formed features, each with the blank, the place and the size its mark has, if any.
json forms_json(const std::vector<Blank>& blanks, const ReportInfo& info) {
  json forms = json::array();
  for (const FormFeature& f : info.forms) {
    forms.push_back({{"blank", nullptr},
                     {"centre_mm", nullptr},
                     {"size_mm", nullptr},
                     {"base_face", f.base},
                     {"faces", f.faces},
                     {"height_mm", f.height},
                     {"direction", f.up ? "up" : "down"},
                     {"meshed", f.meshed},
                     {"label", form_label(f)}});
  }
  for (size_t b = 0; b < blanks.size(); ++b) {
    for (const FormMark& mark : blanks[b].forms) {
      json& entry = forms.at(static_cast<size_t>(mark.form));
      entry["blank"] = b;
      entry["centre_mm"] = {mark.centre.x(), mark.centre.y()};
      entry["size_mm"] = {mark.size.x(), mark.size.y()};
    }
  }
  return forms;
}

// What the cutting takes: the counts of bends, holes and marks, the cut lengths, the sheet and
// its mass.
json cut_list_json(const std::vector<Blank>& blanks, const BlankFigures& all, const json& bends,
                   const json& countersinks, const json& forms, size_t warnings,
                   const ReportInfo& info) {
  int round_holes = 0, cutouts = 0;
  for (const Blank& blank : blanks) {
    for (const Contour& hole : blank.holes) ++(hole.is_circle ? round_holes : cutouts);
  }
  const bool weighed = info.density > 0.0 && info.thickness > 0.0;
  return {{"bends", bends.size()},
          {"holes", round_holes},
          {"cutouts", cutouts},
          {"countersinks", countersinks.size()},
          {"forms", forms.size()},
          {"outer_cut_mm", all.perimeter_mm},
          {"inner_cut_mm", all.cut_length_mm - all.perimeter_mm},
          {"min_rect_mm", {all.min_rect.width, all.min_rect.height}},
          {"area_mm2", all.area_mm2},
          {"thickness_mm", or_null(info.thickness > 0.0, info.thickness)},
          // mm^2 x mm = 1e-9 m^3
          {"mass_kg", or_null(weighed, all.area_mm2 * info.thickness * 1e-9 * info.density)},
          {"warnings", warnings}};
}

}  // namespace

nlohmann::json make_report(const TriMesh& mesh, const FlatResult& flat,
                           const std::vector<Blank>& blanks, const ReportInfo& info) {
  const Fillers fillers = count_fillers(mesh);
  const std::vector<std::string> warnings = report_warnings(flat, blanks, info);
  const json bends = bends_json(blanks, info);
  const json countersinks = countersinks_json(blanks, info);
  const json forms = forms_json(blanks, info);
  const BlankFigures all = measure_blanks(blanks, info.tolerance);
  json figures = figures_json(all);
  figures["bend_count"] = bends.size();
  const Distortion& d = flat.distortion;
  return {
      {"input", info.input},
      {"units", "mm"},
      {"mesh",
       {{"vertices", mesh.vertex_count()},
        {"triangles", mesh.triangle_count() - fillers.triangles},
        {"filled_holes", fillers.holes},
        {"filler_triangles", fillers.triangles}}},
      {"flatten",
       {{"iterations", flat.iterations},
        {"converged", flat.converged},
        {"initial_seconds", flat.initial_seconds},
        {"fem_seconds", flat.fem_seconds}}},
      {"distortion",
       {{"angle", d.angle},
        {"area", d.area},
        {"strain_rms_percent", d.strain_rms_percent},
        {"strain_max_percent", d.strain_max_percent},
        {"area_change_percent", d.area_change_percent},
        {"thinning_max_percent", d.thinning_max_percent},
        {"flipped_triangles", d.flipped_triangles}}},
      {"blank", figures},
      {"blanks", per_blank_json(blanks, info.tolerance)},
      {"bends", bends},
      {"countersinks", countersinks},
      {"forms", forms},
      {"cut_list", cut_list_json(blanks, all, bends, countersinks, forms, warnings.size(), info)},
      {"warnings", warnings},
  };
}

void write_report(const std::filesystem::path& path, const nlohmann::json& report) {
  write_file_atomically(path, [&](std::ostream& out) { out << report.dump(2) << "\n"; });
}

nlohmann::json forming_report(const TriMesh& mesh, const FlatResult& result, double thickness,
                              const SheetMaterial& material, double restraint,
                              const FormingLimitOptions& limits) {
  const FormedStrains strains = formed_strains(mesh, result.major_strain, result.minor_strain);
  const std::vector<double>& area = strains.area;
  double volume = 0.0;  // the part's, from the solved thicknesses
  for (size_t t = 0; t < area.size(); ++t) volume += area[t] * result.thickness[t];
  const FormingLimitCurve curve = forming_limit_curve(limits, material.hardening, thickness);
  const FormingFigures f = forming_figures(area, result.thickness, result.major_strain,
                                           result.minor_strain, thickness, curve, limits);
  nlohmann::json zones = nlohmann::json::object();
  for (size_t z = 0; z < f.zone_fractions.size(); ++z)
    zones[std::string(zone_name(static_cast<FormingZone>(z)))] = f.zone_fractions[z];
  return {{"material", material.name},
          {"thickness_mm", thickness},
          {"restraint_n_per_mm", restraint},
          {"thickness_min_mm", f.thickness_min_mm},
          {"thickness_max_mm", f.thickness_max_mm},
          {"thinning_max_percent", f.thinning_max_percent},
          {"thickening_max_percent", f.thickening_max_percent},
          {"major_strain_max", f.major_strain_max},
          {"minor_strain_at_major_max", f.minor_strain_at_major_max},
          {"flc0_percent", f.flc0_percent},
          {"volume_mm3", volume},
          {"zones", zones}};
}

}  // namespace blankflat
