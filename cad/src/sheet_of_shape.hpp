#pragma once
// Internal to cad/: the sheet of a shape once read, shared by load_sheet() and load_parts().

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "cad/load_sheet.hpp"
#include "occt_read.hpp"
#include "occt_sheet_solid.hpp"

namespace blankflat::cad_detail {

/// Sheet-metal analyses of solids done already, by body index (as describe() numbers bodies).
using AnalysedSolids = std::map<int, SheetSolid>;

/// Throws Error(bad_option) for a CadOptions value out of its range.
void check_cad_options(const CadOptions& options);

/// A file as load_sheet() and load_parts() start from: its shape, and the options with the
/// products they name resolved into bodies (with_named_bodies()).
struct ReadFile {
  ReadShape read;
  CadOptions options;
  double seconds = 0.0;  ///< reading and translating it
};

/// Checks `given` and reads the file at `path`. Throws Error as load_sheet(). Call inside an
/// OcctSession.
ReadFile read_file(const std::filesystem::path& path, const CadOptions& given);

/// Throws Error(bad_option) when `options` names bodies and faces both, or a body that is not
/// one of the file's `bodies` (counted as bodies_of() lists them); `name` is the file's.
void check_bodies(const std::string& name, const CadOptions& options, int bodies);

/// `options` with the products it names (CadOptions::products) added to its bodies as the
/// bodies of their instances, and no product names left. Throws Error(bad_option) naming the
/// file's products when one is named that the file does not have.
CadOptions with_named_bodies(const ReadShape& read, const std::string& name,
                             const CadOptions& options);

/// `text` safe as a file name: every character but letters, digits, '-', '_' and '.' made '_',
/// no leading dot.
std::string safe_name(const std::string& text);

/// Throws Error(not_a_sheet): --bodies names body `body`, which is no sheet (`note` says why).
[[noreturn]] void refuse_named_body(const std::string& name, int body, const std::string& note);

/// The warnings of the file as read, for every sheet of it.
std::vector<std::string> file_warnings(const ReadShape& read);

/// What load_sheet() gives for the shape `read` of the file at `path`, but the timings: the
/// faces or bodies `options` picks, each sheet-metal solid developed through its side, the loose
/// faces sewn. Solids in `analysed` are not analysed again. Throws Error as load_sheet().
/// Call inside an OcctSession.
CadSheet sheet_of_shape(const ReadShape& read, const std::filesystem::path& path,
                        const CadOptions& options, const AnalysedSolids& analysed = {});

}  // namespace blankflat::cad_detail
