#include "export/report.hpp"

#include <fmt/format.h>

#include <ostream>

#include "mesh/atomic_file.hpp"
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
          {"lines", f.lines},
          {"arcs", f.arcs},
          {"circles", f.circles}};
}

}  // namespace

nlohmann::json make_report(const TriMesh& mesh, const FlatResult& flat, const std::vector<Blank>& blanks,
                           const ReportInfo& info) {
  TriMesh filler;
  filler.V = mesh.V;
  std::vector<int> filler_rows;
  const bool tagged = mesh.face_tags.size() == mesh.F.rows();
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    if (tagged && mesh.face_tags(t) == kFillerTag) filler_rows.push_back(t);
  }
  filler.F.resize(static_cast<Eigen::Index>(filler_rows.size()), 3);
  for (size_t i = 0; i < filler_rows.size(); ++i) filler.F.row(static_cast<Eigen::Index>(i)) = mesh.F.row(filler_rows[i]);
  int filled_holes = 0;
  if (!filler_rows.empty()) triangle_components(filler, &filled_holes);

  std::vector<std::string> warnings = info.warnings;
  if (!flat.converged) {
    warnings.push_back(fmt::format("the flattening did not reach equilibrium in {} iterations; the blank is "
                                   "usable but its strain figures are not final", flat.iterations));
  }
  if (flat.distortion.flipped_triangles > 0) {
    warnings.push_back(fmt::format("{} flat triangles are flipped; the blank outline may be wrong near them",
                                   flat.distortion.flipped_triangles));
  }
  nlohmann::json per_blank = nlohmann::json::array();
  for (size_t b = 0; b < blanks.size(); ++b) {
    per_blank.push_back(figures_json(measure_blanks({blanks[b]}, info.tolerance)));
    for (const std::string& w : blanks[b].warnings) {
      warnings.push_back(blanks.size() > 1 ? fmt::format("blank {}: {}", b + 1, w) : w);
    }
  }
  const Distortion& d = flat.distortion;
  return {
      {"input", info.input},
      {"units", "mm"},
      {"mesh",
       {{"vertices", mesh.vertex_count()},
        {"triangles", mesh.triangle_count() - static_cast<int>(filler_rows.size())},
        {"filled_holes", filled_holes},
        {"filler_triangles", static_cast<int>(filler_rows.size())}}},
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
      {"blank", figures_json(measure_blanks(blanks, info.tolerance))},
      {"blanks", per_blank},
      {"warnings", warnings},
  };
}

void write_report(const std::filesystem::path& path, const nlohmann::json& report) {
  write_file_atomically(path, [&](std::ostream& out) { out << report.dump(2) << "\n"; });
}

}  // namespace blankflat
