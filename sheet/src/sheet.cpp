#include "sheet/sheet.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "holes.hpp"
#include "mesh/topology.hpp"
#include "seams.hpp"
#include "sheet_work.hpp"

namespace blankflat {

namespace {

using sheet_detail::SheetWork;

void check_options(const SheetOptions& o) {
  if (!std::isfinite(o.gap_tolerance))
    throw Error("sheet gap tolerance must be a finite number of mm (0 turns stitching off)",
                ErrorCode::bad_option);
  if (!std::isfinite(o.min_loop_length))
    throw Error("sheet minimum loop length must be a finite number of mm (0 keeps every loop)",
                ErrorCode::bad_option);
  if (!(o.hole_curvature >= 0.0 && o.hole_curvature < 2.0 * std::numbers::pi))
    throw Error("sheet hole curvature must be in [0, 2 pi) radians (default 0.4)",
                ErrorCode::bad_option);
}

void check_indices(const TriMesh& mesh) {
  if (mesh.triangle_count() == 0)
    throw Error("the mesh has no triangles: give a surface mesh or a part with faces",
                ErrorCode::bad_mesh);
  const int nv = mesh.vertex_count();
  if (mesh.F.size() > 0 && (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= nv))
    throw Error(
        fmt::format("the mesh has triangles that refer to vertices outside 0..{}: the mesh is "
                    "malformed; re-export it",
                    nv - 1),
        ErrorCode::bad_mesh);
}

sheet_detail::EdgeSet user_cut(const SheetWork& w, const std::vector<int>& cad_edges) {
  sheet_detail::EdgeSet cut;
  for (int cad_edge : cad_edges) {
    bool found = false;
    for (const auto& [key, curve] : w.edge_curve)
      if (curve >= 0 && curve < static_cast<int>(w.curves.size()) &&
          w.curves[curve].cad_edge == cad_edge) {
        cut.insert(key);
        found = true;
      }
    if (!found)
      throw Error(
          fmt::format(
              "cut edge {} is not an edge of the meshed faces: give the index of a CAD edge "
              "of the selected faces, as 'blankflat info' lists the edges",
              cad_edge),
          ErrorCode::bad_option);
  }
  return cut;
}

struct LoopClasses {
  std::vector<int> holes;  // indices into the loop list
  int outer = -1;
  std::vector<int> ends;  // non-hole loops other than the outer one
};

LoopClasses classify(const SheetWork& w, const std::vector<std::vector<int>>& loops,
                     double hole_curvature) {
  const auto angles = sheet_detail::angle_sums(w);
  std::vector<double> k(loops.size());
  for (size_t i = 0; i < loops.size(); ++i)
    k[i] = sheet_detail::enclosed_curvature(angles, loops[i]);
  LoopClasses c;
  for (size_t i = 0; i < loops.size(); ++i)
    if (std::abs(k[i]) > hole_curvature && (c.outer < 0 || k[i] > k[c.outer]))
      c.outer = static_cast<int>(i);
  if (c.outer < 0) c.outer = static_cast<int>(std::max_element(k.begin(), k.end()) - k.begin());
  for (size_t i = 0; i < loops.size(); ++i) {
    if (static_cast<int>(i) == c.outer) continue;
    (std::abs(k[i]) <= hole_curvature ? c.holes : c.ends).push_back(static_cast<int>(i));
  }
  return c;
}

std::string closed_message(int index, int triangles) {
  return fmt::format(
      "sheet {} ({} triangles) is a closed surface with no boundary, so it has no flat blank: "
      "select only "
      "the faces to develop (one side of the sheet), or give CAD edges to cut it open along with "
      "--cut-edges "
      "('blankflat info' lists the edges by index)",
      index, triangles);
}

Sheet prepare_one(SheetWork s, int index, const SheetOptions& o, SheetReport& r) {
  auto loops = boundary_loops(s.to_mesh());
  if (loops.empty()) throw Error(closed_message(index, s.face_count()), ErrorCode::closed_surface);
  // The longest loop is never a gap, so a tiny part is not closed up.
  std::vector<std::vector<int>> short_loops = loops;
  if (!short_loops.empty()) {
    const auto longest =
        std::max_element(short_loops.begin(), short_loops.end(), [&](const auto& x, const auto& y) {
          return sheet_detail::loop_length(s, x) < sheet_detail::loop_length(s, y);
        });
    short_loops.erase(longest);
  }
  if (const int closed = sheet_detail::close_short_loops(s, short_loops, o.min_loop_length);
      closed > 0) {
    r.gaps_closed += closed;
    loops = boundary_loops(s.to_mesh());
    if (loops.empty())
      throw Error(closed_message(index, s.face_count()), ErrorCode::closed_surface);
  }

  Sheet sheet;
  LoopClasses c = classify(s, loops, o.hole_curvature);
  // Every cut joins two loops, so this ends after at most one cut per loop.
  while (!c.ends.empty()) {
    Seam seam;
    seam.source = sheet_detail::cut_seam(s, loops[c.outer], loops[c.ends.front()], &seam.vertices);
    sheet.seams.push_back(std::move(seam));
    loops = boundary_loops(s.to_mesh());
    c = classify(s, loops, o.hole_curvature);
  }

  // A disk with h holes has Euler characteristic 1 - h; anything lower has handles.
  const long long edges = static_cast<long long>(sheet_detail::edge_faces(s).size());
  const long long euler = s.vertex_count() - edges + s.face_count();
  const long long holes = static_cast<long long>(c.holes.size());
  if (euler != 1 - holes)
    throw Error(
        fmt::format(
            "sheet {} ({} triangles) has {} handle(s) (like a torus or a pipe junction), so "
            "it does not open into one flat piece: give CAD edges to cut it along with "
            "--cut-edges ('blankflat info' lists the edges by index)",
            index, s.face_count(), (1 - holes - euler) / 2),
        ErrorCode::closed_surface);

  sheet.outer = loops[c.outer];
  for (int h : c.holes) sheet.holes.push_back(loops[h]);
  if (o.holes != HoleHandling::keep && !sheet.holes.empty()) {
    sheet.filler_triangles = sheet_detail::fill_holes(s, sheet.holes);
    sheet.holes_filled = true;
    r.holes_filled += static_cast<int>(sheet.holes.size());
  }
  r.holes += static_cast<int>(sheet.holes.size());
  r.filler_triangles += sheet.filler_triangles;
  r.seams += static_cast<int>(sheet.seams.size());
  sheet.mesh = s.to_mesh();
  sheet.source_vertex = std::move(s.source);
  return sheet;
}

}  // namespace

std::vector<Sheet> prepare_sheets(const TriMesh& mesh, const SheetOptions& options,
                                  SheetReport* report) {
  check_options(options);
  check_indices(mesh);
  SheetReport r;
  SheetWork w = SheetWork::from_mesh(mesh);
  r.degenerate_triangles = sheet_detail::drop_degenerate(w);
  r.stitched_vertices = sheet_detail::stitch_gaps(w, options.gap_tolerance);
  if (w.F.empty())
    throw Error(
        "every triangle of the mesh is degenerate (zero area): check the mesh's units and export",
        ErrorCode::bad_mesh);
  const sheet_detail::EdgeSet cut = user_cut(w, options.cut_edges);
  r.cut_edges = static_cast<int>(cut.size());
  r.split_vertices = sheet_detail::split_vertices(w, cut);

  int count = 0;
  const Eigen::VectorXi component = triangle_components(w.to_mesh(), &count);
  std::vector<Sheet> sheets;
  for (int c = 0; c < count; ++c) {
    std::vector<char> keep(w.F.size());
    for (int f = 0; f < w.face_count(); ++f) keep[f] = component[f] == c;
    sheets.push_back(prepare_one(w.subset(keep), c, options, r));
  }
  r.sheets = count;
  if (report) *report = r;
  return sheets;
}

}  // namespace blankflat
