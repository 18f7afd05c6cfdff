#pragma once
// The cut list of an assembly: one row per part with its quantity, totals per thickness.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace blankflat {

/// One part of the cut list; unknown figures are empty.
struct CutListPart {
  std::string name;      ///< the part's name, as its files are named
  std::string product;   ///< the product's name in the file; empty when none
  std::string material;  ///< as the file names it; empty when none
  int quantity = 1;
  std::string status;  ///< "ok", or "failed" (then `note` says why)
  std::string note;
  std::optional<double> thickness_mm, width_mm, height_mm, area_mm2, cut_length_mm, mass_kg;
  std::optional<int> holes, bends;
};

/// A body that gets no blank, and why.
struct CutListSkipped {
  std::string name;
  std::string product;  ///< the product's name in the file; empty when none
  int quantity = 1;
  std::string reason;
};

struct CutList {
  std::vector<CutListPart> parts;
  std::vector<CutListSkipped> skipped;
};

/// The pieces of one thickness: every quantity added up.
struct ThicknessTotal {
  double thickness_mm = 0.0;
  int pieces = 0;                 ///< blanks to cut: the parts' quantities added
  double area_mm2 = 0.0;          ///< blank area times quantity, added
  std::optional<double> mass_kg;  ///< the same for the mass, when every part has one
};

/// The totals of the parts developed ("ok"), one per thickness (within 1 µm), thinnest first.
/// Parts without a thickness (surfaces given none) are left out.
std::vector<ThicknessTotal> thickness_totals(const CutList& list);

/// Writes the cut list as CSV through write_file_atomically: a head row, then one row per part
/// (kind "part"), per thickness (kind "total": quantity the pieces, area and mass the totals)
/// and per skipped body (kind "skipped", its reason in `note`). Columns: kind, name, product,
/// quantity, thickness_mm, material, blank_w_mm, blank_h_mm, area_mm2, cut_length_mm, holes,
/// bends, mass_kg, status, note. Throws Error when it cannot be written.
void write_cut_list_csv(const std::filesystem::path& path, const CutList& list);

}  // namespace blankflat
