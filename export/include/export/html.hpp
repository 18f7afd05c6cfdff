#pragma once
// HTML pages for people looking over blanks: one page per part (drawing, strain map, bends, cut
// list, warnings, links to the files) and one index over a batch (a row and a thumbnail per
// part). Every page is a single self-contained file: no network, no external scripts, fonts or
// styles, so it works opened from disk or mailed. All text from parts and messages is
// HTML-escaped.

#include <Eigen/Core>
#include <filesystem>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "export/cut_list.hpp"
#include "export/part_outputs.hpp"
#include "export/sketch.hpp"

namespace blankflat {

struct PartPageOptions {
  /// A strain map of up to this many bytes is put into the page; a larger one is linked, so
  /// the page of a big noisy part stays quick to open.
  std::size_t inline_strain_bytes = 2'000'000;
  double drawing_margin_mm = 2.0;  ///< around the blank in the drawing
};

/// Writes the page of one part from its report (make_report's keys, with `sketch`, `sheet`
/// and `timings` when present): the part's name and key figures; the blank drawing from the
/// sketch, an inline SVG with a viewBox in mm (the sketch's box plus the margin, then a strip
/// below for the scale bar) and a scale bar of a round length in mm; the strain map
/// (`strain_svg`, the text of the strain SVG file, inlined when given and not larger than
/// `inline_strain_bytes`, else linked when files.strain_svg names it); the bend table; the
/// cut list; every warning in full; links to the files that exist.
void write_part_page(std::ostream& out, const nlohmann::json& report, const PartFiles& files,
                     const std::string& strain_svg = {}, const PartPageOptions& options = {});
/// The same to `path` through write_file_atomically; the strain map is read from
/// files.strain_svg beside `path`. Throws Error when the page cannot be written or the
/// report's sketch is malformed.
void write_part_page(const std::filesystem::path& path, const nlohmann::json& report,
                     const PartFiles& files, const PartPageOptions& options = {});

/// One part of a batch as the index shows it; unknown figures are empty.
struct IndexRow {
  std::string name;    ///< the part's output key (folder/path), shown and searched
  std::string status;  ///< "ok", "skipped" (up to date) or "failed"
  std::string error;   ///< why a failed part failed
  std::string code;    ///< the error's code when the record has one
  /// The part page's path relative to the index, '/'-separated and not yet URL-encoded (the
  /// writer encodes it); empty when the part has no page.
  std::string link;
  double seconds = 0.0;
  std::optional<int> quantity;  ///< pieces of it to cut (an assembly's instances)
  std::optional<double> thickness_mm;
  std::string material;  ///< as the file names it; empty when unknown
  std::optional<double> width_mm, height_mm, area_mm2, cut_length_mm;
  std::optional<double> strain_rms_percent, strain_max_percent, thinning_max_percent;
  /// A one-step blank's forming (thinning_max_percent is then the forming's): its thickening
  /// max and the crack and marginal zones' shares of its area, in percent.
  std::optional<double> thickening_max_percent, crack_percent, marginal_percent;
  std::optional<int> bends, warnings;
  Sketch sketch;  ///< drawn as the thumbnail when not empty
};

/// The batch as a whole, for the index's head.
struct BatchFacts {
  std::string title = "blankflat batch";
  double elapsed_seconds = 0.0;  ///< wall-clock time of the run (merged runs: their times added)
  int runs = 1;                  ///< summaries merged into this index
  std::string options;           ///< the options the parts were made with, as given
  /// False for an assembly's page, one run of one file: the elapsed time, the rate, the
  /// options and the count of skipped parts are left out.
  bool run_figures = true;
  /// An assembly's cut list: the pieces, area and mass per thickness, and the bodies that got
  /// no blank (name, reason); shown below the table when not empty.
  std::vector<ThicknessTotal> totals;
  std::vector<CutListSkipped> skipped;
};

struct IndexOptions {
  /// The box a thumbnail is fitted into on screen, CSS pixels.
  int thumbnail_width_px = 110;
  int thumbnail_height_px = 66;
  /// Thumbnail coordinates are whole units of 1/thumbnail_units of the part's larger side.
  int thumbnail_units = 200;
  int thumbnail_contour_points = 80;  ///< most points per contour in a thumbnail
  /// Most points per thumbnail: holes beyond it are left out, smallest first, so one part
  /// with thousands of holes cannot swell the index.
  int thumbnail_points = 400;
};

/// Writes the batch index: at the top the counts by status, the elapsed time, parts per minute
/// (parts not up to date per minute of elapsed time) and the options; then a table with one
/// row per part: thumbnail (outline, holes, bend lines; an inline SVG), name linking to its
/// page, status (a failed part's reason and code beneath), quantity, thickness, material,
/// blank size, area, cut length,
/// bends, strain rms and max, thinning, warnings, seconds; when any row has forming figures,
/// thickening and the crack and marginal shares after thinning. Numeric cells carry their value in
/// data-v; a few lines of plain JavaScript sort by any column (a click on its head) and filter
/// by status or text, and apply a sort given in the URL (index.html#sort=area, #sort=-area
/// descending; the keys are the columns' data-key). Without JavaScript it is a static table.
/// Then, when the facts have them, the cut list's totals per thickness and the skipped bodies.
/// A 1,000-part batch of realistic parts stays under 5 MB (tests/test_html.cpp).
void write_batch_index(std::ostream& out, const std::vector<IndexRow>& rows,
                       const BatchFacts& facts, const IndexOptions& options = {});
/// The same to `path` through write_file_atomically. Throws Error when it cannot be written.
void write_batch_index(const std::filesystem::path& path, const std::vector<IndexRow>& rows,
                       const BatchFacts& facts, const IndexOptions& options = {});

/// `text` with & < > " ' as character references, for text and attribute values of HTML and
/// of SVG (XML).
std::string escape_markup(const std::string& text);

}  // namespace blankflat
