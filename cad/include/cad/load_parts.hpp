#pragma once
// Reading a STEP or IGES file of several parts (an assembly): one sheet per part.

#include <filesystem>
#include <string>
#include <vector>

#include "cad/load_sheet.hpp"
#include "core/error.hpp"

namespace blankflat {

/// A part of a file with a blank of its own: a sheet-metal product of an assembly, or a
/// sheet-metal body of a file without product structure.
struct CadPart {
  /// Unique in the file (whatever the case of its letters) and safe as a file name: the
  /// product's name with every character but letters, digits, '-', '_' and '.' made '_', else
  /// "body-N" after its first body; a product of several solids adds "-K" (K from 1) to each;
  /// a name taken already, or "cutlist", gets "-2", "-3", ...
  std::string name;
  std::string product;   ///< the product's name as the file gives it; empty when none
  std::string material;  ///< the material the file names for it; empty when none
  std::string colour;    ///< its solid's surface colour as #rrggbb; empty when the file gives none
  /// How many the file holds: its instances in the product tree and the bodies the same up to a
  /// rigid motion (congruent within the sewing tolerance) that it writes apart.
  int quantity = 1;
  std::vector<int>
      bodies;  ///< each one's body index (as describe() lists them), the developed first
  /// Its instances are placed mirrored (a negative-determinant placement): it is the
  /// opposite-hand part of its product, counted and developed apart from the product itself.
  bool mirrored = false;
  CadSheet sheet;  ///< empty when `error` says why the part could not be developed
  /// Why the part could not be developed (the Error's message; the other parts still are);
  /// empty when it was.
  std::string error;
  ErrorCode error_code = ErrorCode::other;  ///< the Error's code, with `error`
};

/// Bodies of the file that get no blank: hardware, machined or printed parts.
struct SkippedBody {
  std::string name;         ///< as CadPart::name (a product's name, "body-N")
  std::string product;      ///< the product's name as the file gives it; empty when none
  std::vector<int> bodies;  ///< its instances' body indices
  std::string reason;       ///< why it is no sheet, as describe() tells it
};

/// The parts of a file.
struct CadParts {
  /// True when each part has a blank of its own: the bodies chosen (every one, or
  /// CadOptions::bodies) hold more than one instance of a sheet-metal solid, and no faces are
  /// picked. False: `parts` holds one part, the whole sheet that load_sheet() gives.
  bool assembly = false;
  std::vector<CadPart> parts;
  std::vector<SkippedBody> skipped;
  /// Of the file rather than a part (the reader's own, a unit it assumes); in a single part's
  /// sheet too.
  std::vector<std::string> warnings;
  double read_seconds = 0.0;  ///< reading and translating the file, the product structure with it
};

/// Reads the file at `path` once and gives its parts. Groups the solids into products: the
/// instances of one product in the file's tree (STEP's product structure, read with
/// OpenCASCADE's XDE), bodies congruent to one another, and a product's mirrored instances
/// apart. Sorts each product by its first instance: a sheet-metal solid gets a part, anything
/// else is skipped with its reason. Shells and loose faces, when there are sheet-metal parts
/// beside them, make one part named "surfaces". The face and edge numbers in each sheet are the
/// file's, as load_sheet() gives them. Throws Error as load_sheet(), and with code not_a_sheet
/// listing every body when no body chosen is a sheet or a surface.
///
/// Process-wide state: as load_sheet().
CadParts load_parts(const std::filesystem::path& path, const CadOptions& options = {});

}  // namespace blankflat
