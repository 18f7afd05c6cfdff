#pragma once
// The parts of an assembly through every stage: one blank per part, and the cut list.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cad/load_parts.hpp"
#include "pipeline.hpp"

namespace blankflat::app {

/// The file names of an assembly's own outputs in OUT/<stem>/, beside its parts' files.
inline constexpr const char* kCutListCsv = "cutlist.csv";
inline constexpr const char* kCutListPage = "cutlist.html";
inline constexpr const char* kAssemblyReport = "cutlist.json";

/// Develops each part of `parts` (an assembly: parts.assembly) as flatten_part does one, into
/// `outdir`/<input's stem>/<part name>.*, each report carrying its `part` (part_json()). A part
/// that fails is told in the cut list and leaves no outputs; the others go on. Then writes
/// cutlist.csv (export/cut_list.hpp), cutlist.html (with options.html_page: the parts' table,
/// linking their pages, and the totals per thickness) and, last, the assembly's report
/// cutlist.json: `input`, `options_fingerprint`, `assembly` {parts: [part_json() with status
/// ("ok" or "failed"), report (the part's report file) or error and code], skipped: [{name,
/// product, bodies, reason}], totals: [{thickness_mm, pieces, area_mm2, mass_kg}]}, `warnings` (the
/// file's) and `timings` {read_seconds}. Removes the outputs in that folder of parts an earlier
/// run wrote and this one does not. Returns the assembly's report. Throws Error when an output
/// cannot be written.
nlohmann::json flatten_assembly(const std::filesystem::path& input, CadParts& parts,
                                const std::filesystem::path& outdir, const PartOptions& options,
                                const std::function<void(const std::string&)>& status = {});

/// Removes from `folder` (an assembly's OUT/<stem>/) the outputs of parts not named in `keep`
/// (part names) and, when `keep` is empty, the assembly's own files: what a run of the same
/// file leaves of an earlier one. Other files are left alone.
void remove_assembly_outputs(const std::filesystem::path& folder,
                             const std::vector<std::string>& keep);

}  // namespace blankflat::app
