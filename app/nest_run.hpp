#pragma once
// `blankflat nest`: blanks grouped by thickness and material, each group nested onto stock
// sheets (or a coil strip), and the sheets written for the cutter.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "nest/nest_sheets.hpp"
#include "nest_inputs.hpp"

namespace blankflat::app {

struct NestRunOptions {
  std::vector<StockSheet> sheets = {{3000.0, 1500.0}};  ///< sizes at hand, unless strip_width
  double strip_width = 0.0;  ///< > 0: one coil strip of this width per group, instead of sheets
  double spacing = 5.0;      ///< mm between parts, and between a part and a hole it sits in
  double margin = 10.0;      ///< mm kept clear along the sheet's (or strip's) edges
  /// The turns a blank may take, degrees counter-clockwise.
  std::vector<double> rotations = {0.0, 90.0, 180.0, 270.0};
  bool grain = false;  ///< blanks keep their rolling direction along the sheet's length
  /// Bend lines within `bend_tolerance_deg` of across the sheet's length (its rolling direction)
  bool bend_across_grain = false;
  double bend_tolerance_deg = 30.0;
  bool in_holes = true;     ///< small blanks may go into large blanks' holes
  bool bend_lines = false;  ///< the sheets also carry each blank's bend lines, labels and marks
  double time_limit_seconds = 60.0;  ///< for the whole run, shared among the groups by copies
  bool two_threads = true;
  /// Hears a line to show whenever a group's nest improves: the group, sheets and utilisation.
  std::function<void(const std::string&)> progress;
};

/// Throws Error (bad_option) for no stock, a size or strip width not above 0, a negative
/// spacing, margin or time limit, margins or a spacing that leave a sheet no room, no
/// rotation, or a bend tolerance outside [0, 90].
void check_nest_run_options(const NestRunOptions& options);

struct NestRunResult {
  nlohmann::json report;              ///< what nest.json holds
  std::vector<std::string> unplaced;  ///< one line per blank with copies no sheet takes
  std::vector<std::string> lines;     ///< one line per group: copies, sheets, utilisation, folder
};

/// Nests each group of `inputs` (same thickness and material) and writes, under `outdir`:
/// `<group>/sheet-<n>.dxf` per sheet (the sheet's outline on layer SHEET, each placed blank's
/// contours on their own layers, with options.bend_lines its other entities too, its part
/// name as TEXT on layer NOTES), `<group>/nest.svg` (the group's sheets), `nest.html` (every
/// group's sheets and the bill of sheets) and last `nest.json`: `units`, `settings`,
/// `groups` [{folder, thickness_mm, material, stock, sheets [{file, length_mm, width_mm,
/// used_length_mm, utilisation_percent, copies}], bill [{length_mm, width_mm, count}],
/// placements [{part, piece, instance, dxf, sheet, rotation_deg, x, y}: the part's own DXF
/// turned about its origin by rotation_deg, then moved by (x, y) onto sheet `sheet` (from
/// 1)], unplaced [{part, piece, copies, reason}], part_area_mm2, sheet_area_mm2,
/// utilisation_percent}], `warnings`. Removes sheets an earlier run wrote there that this one
/// does not. Every nest is checked with exact polygon arithmetic before anything is written.
/// Throws Error (bad_option) as check_nest_run_options does, (write_failed) when an output
/// cannot be written.
NestRunResult run_nest(const NestInputs& inputs, const std::filesystem::path& outdir,
                       const NestRunOptions& options);

}  // namespace blankflat::app
