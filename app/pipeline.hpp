#pragma once
// One part through every stage: read, prepare the sheets, flatten, lay out, export.

#include <array>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cad/isolated_read.hpp"
#include "cad/load_parts.hpp"
#include "export/blanks.hpp"
#include "export/dxf.hpp"
#include "export/orient.hpp"
#include "flatten/flatten.hpp"
#include "forming/limits.hpp"
#include "mesh/clean.hpp"
#include "sheet/sheet.hpp"

namespace blankflat::app {

/// Every stage's options, with the library's defaults.
struct PartOptions {
  CadOptions cad;
  /// STEP and IGES are read in a child process (load_sheet_isolated) within these limits.
  IsolationOptions reading;
  CleanOptions clean;  ///< mesh files only (STL needs welding)
  SheetOptions sheet;
  FlattenOptions flatten;
  FormingLimitOptions forming_limits;  ///< --method onestep: the zones of the report
  OrientOptions orient;
  ContourOptions contours;
  DxfOptions dxf;
  bool flat_mesh = false;   ///< also write <stem>.flat.obj and <stem>.flat.ply
  bool strain_map = false;  ///< also write <stem>.strain.svg (a one-step blank's: its thinning)
  bool fld = false;         ///< a one-step blank: also write <stem>.fld.svg and <stem>.zones.svg
  bool html_page = false;   ///< also write <stem>.html, the part's page (export/html.hpp)
  double density = 0.0;     ///< kg/m^3 for the cut list's mass; 0 gives none
  /// Parts whose mesh has more triangles than this are refused before the solve, so one huge
  /// part cannot take the machine down; raise it or coarsen with --deflection.
  int max_triangles = 3'000'000;
  /// A part whose flat pattern strains the sheet by more than this rms, in percent, is refused:
  /// no sheet stretches that far, so no blank of it is right. 0 turns the check off.
  double max_strain_percent = 25.0;
  std::string options_fingerprint;  ///< stored in the report so batch can tell stale outputs
};

/// Removes the files `stem` + each suffix of kPartOutputs (export/part_outputs.hpp) in `outdir`
/// but those in `keep`.
void remove_part_outputs(const std::filesystem::path& outdir, const std::string& stem,
                         const std::vector<std::filesystem::path>& keep = {});

/// The `part` key of a report: name, quantity, bodies, product, material, colour (null where
/// the file gives none) and mirrored.
nlohmann::json part_json(const CadPart& part);

/// Every stage after reading for `sheet`, read from `input`: writes <stem>.* into `outdir` as
/// flatten_part() does, the report carrying `part` unless it is null. Throws Error naming the
/// file from any stage.
nlohmann::json develop_sheet(const std::filesystem::path& input, const std::string& stem,
                             CadSheet sheet, const std::filesystem::path& outdir,
                             const PartOptions& options, const nlohmann::json& part,
                             const std::function<void(const std::string&)>& status = {});

/// Flattens `input` and writes <stem>.dxf, <stem>.svg and, last, <stem>.json into `outdir`
/// (created when missing), plus the optional outputs. A STEP or IGES file whose parts each get
/// a blank (load_parts: an assembly) is written by flatten_assembly() into `outdir`/<stem>/
/// instead, and its report returned. The report carries the blank's `sketch`
/// (export/html.hpp), from which the part page and a batch's index draw it. Afterwards `outdir`
/// holds exactly this run's outputs of the part: those of an earlier run that this one leaves
/// out are removed once the new ones are complete, and when a stage fails the earlier ones are
/// removed too, so a failed part leaves none. Returns the report. Throws Error from any stage,
/// and before reading when `outdir` holds the outputs of another input of the same stem
/// (a.igs after a.step), which are left as they are; `status` is told what runs now.
nlohmann::json flatten_part(const std::filesystem::path& input, const std::filesystem::path& outdir,
                            const PartOptions& options,
                            const std::function<void(const std::string&)>& status = {});

}  // namespace blankflat::app
