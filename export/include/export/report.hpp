#pragma once
// The JSON report of one part: what went in, how the flattening went, how much the sheet had to
// stretch, and the blank's figures. Key names are fixed so scripts can rely on them.

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/bend.hpp"
#include "core/countersink.hpp"
#include "core/form.hpp"
#include "core/trimesh.hpp"
#include "export/blanks.hpp"
#include "export/orient.hpp"
#include "flatten/flatten.hpp"
#include "forming/limits.hpp"

namespace blankflat {

/// Figures of one or several blanks (several: summed, boxes around all of them).
struct BlankFigures {
  double area_mm2 = 0.0;                              ///< material area: outer contours minus holes
  double perimeter_mm = 0.0;                          ///< length of the outer contours
  double cut_length_mm = 0.0;                         ///< length of all contours, holes included
  Eigen::Vector2d bbox_mm = Eigen::Vector2d::Zero();  ///< axis-aligned box [w, h]
  MinRectangle min_rect;  ///< minimum-area rotated rectangle around the outer contours
  int outer_contours = 0;
  int inner_contours = 0;
  int lines = 0, arcs = 0, circles = 0;  ///< written entities' segments
  int closed_corners = 0;                ///< Blank::closed_corners, summed
};

/// Measures blanks exactly (arcs included); the minimum rectangle from the outer contours
/// tessellated within `tolerance` / 10 mm.
BlankFigures measure_blanks(const std::vector<Blank>& blanks, double tolerance = 0.01);

struct ReportInfo {
  std::string input;                  ///< the input file as the user named it
  std::vector<std::string> warnings;  ///< from earlier stages (reading, hole filling, ...)
  double tolerance = 0.01;            ///< the chordal tolerance the contours were made with
  std::vector<SheetBend> bends;       ///< the part's bends; the blanks' bend lines index them
  /// the part's countersinks and counterbores; the blanks' marks index them
  std::vector<Countersink> countersinks;
  std::vector<FormFeature> forms;  ///< the part's formed features; the blanks' marks index them
  double thickness = 0.0;          ///< sheet thickness, mm; 0 when unknown
  double density = 0.0;            ///< kg/m^3 for the mass; 0 when not given
};

/// The report: `input`, `units` ("mm"), `mesh` {vertices, triangles (real ones), filled_holes
/// (connected patches of filler triangles), filler_triangles}, `flatten` {iterations, converged,
/// initial_seconds, fem_seconds}, `distortion` {angle, area, strain_rms_percent,
/// strain_max_percent, area_change_percent, thinning_max_percent, flipped_triangles}, `blank`
/// {area_mm2, perimeter_mm, cut_length_mm, bbox_mm [w, h], min_rect_mm [w, h], outer_contours,
/// inner_contours, lines, arcs, circles, closed_corners, bend_count}, `blanks` (the same per
/// blank), `bends` (one per bend in the blanks' order, then bends without a line: blank (its index
/// in `blanks`), faces, shape, angle_deg, inner_radius_mm, direction "up"/"down", k_factor,
/// allowance_mm, deduction_mm, length_mm (of its pieces), line [[x, y], [x, y]], pieces
/// [[[x, y], [x, y]], ...] (the line's parts on the blank: the line itself unless notches cut
/// the bend zone); null where unknown),
/// `countersinks` (one per countersink or counterbore: blank (index in `blanks`), centre_mm [x, y],
/// null where it has no mark; face, kind "countersink"/"counterbore", cut_diameter_mm (the hole
/// cut), diameter_mm (where it opens), angle_deg (null for a counterbore), side "outer"/"inner",
/// label), `forms` (one per formed feature standing inside one flat face: blank, centre_mm
/// [x, y] and size_mm [w, h] of its foot, null where it has no mark; base_face, faces,
/// height_mm, direction "up"/"down", meshed (false: left out of the blank, --forms outline),
/// label), `cut_list` {bends, holes (round), cutouts (other inner contours), countersinks, forms,
/// outer_cut_mm, inner_cut_mm, min_rect_mm, area_mm2, thickness_mm, mass_kg, warnings} and
/// `warnings` (info's, the blanks', and non-convergence or flipped triangles).
nlohmann::json make_report(const TriMesh& mesh, const FlatResult& flat,
                           const std::vector<Blank>& blanks, const ReportInfo& info);

/// The report's `forming` object of a one-step blank (FlattenMethod::onestep; `flat` carries
/// its per-triangle thickness and strains), over the real triangles of `mesh`: material,
/// thickness_mm (before forming), restraint_n_per_mm, thickness_min_mm, thickness_max_mm,
/// thinning_max_percent, thickening_max_percent, major_strain_max and
/// minor_strain_at_major_max (true strains), flc0_percent (engineering), volume_mm3 (the part's,
/// its area times the solved thicknesses: the blank's area times thickness_mm), and `zones`,
/// the area fraction of each forming zone: crack, marginal, safe, insufficient_stretch,
/// wrinkle_tendency.
nlohmann::json forming_report(const TriMesh& mesh, const FlatResult& flat, double thickness,
                              const SheetMaterial& material, double restraint,
                              const FormingLimitOptions& limits);

/// Writes `report` (indented) through write_file_atomically. Throws Error when it cannot.
void write_report(const std::filesystem::path& path, const nlohmann::json& report);

}  // namespace blankflat
