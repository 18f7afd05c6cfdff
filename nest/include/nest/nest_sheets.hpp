#pragma once
// Nesting onto stock sheets: every copy of every part onto as few sheets as it can, each part
// inside the sheet's margin, the last sheet used along as little of its length as it can.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "nest/nest_strip.hpp"
#include "nest/strip.hpp"

namespace blankflat {

/// A stock sheet, its length along x and its width along y, from its corner at the origin.
struct StockSheet {
  double length = 0.0, width = 0.0;
};

struct SheetProblem {
  std::vector<StripItem> items;
  /// The sizes at hand, as many of each as it takes. A new sheet is of the first size, in this
  /// order, that the copy opening it fits.
  std::vector<StockSheet> stock;
  double margin = 0.0;  ///< kept clear along every sheet's edges
};

/// Where one copy goes: on sheet `sheet` (an index into SheetNest::sheets), its item's shape
/// turned by rotation_deg about its own origin, then moved by offset in the sheet's frame.
struct SheetPlacement {
  int item = 0;
  int sheet = 0;
  double rotation_deg = 0.0;
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
};

struct SheetNest {
  std::vector<SheetPlacement> placements;  ///< every copy that fits a sheet
  std::vector<int> sheets;                 ///< per sheet used: the index of its size in stock
  std::vector<double> utilisation;         ///< per sheet used: its parts' area over its area
  std::vector<int> unplaced;  ///< the item of each copy that fits no size of sheet at any turn
  double seconds = 0.0;
  long evaluations = 0;  ///< placement orders tried, over both searches
};

/// Nests the copies onto sheets: each copy placed bottom-left (as nest_strip does) on the
/// first sheet it fits, in the order the sheets were opened, or on a new one; the order of the
/// copies searched (as nest_strip does) for the fewest sheets, then the least length used of
/// the last. A copy that fits no size at any of its rotations is left out and listed.
/// options.progress hears each better nest (see StripProgress). Throws
/// Error (bad_option) for no stock, a size not above 0 or not finite, a negative or
/// non-finite margin, margins that leave a sheet no room, and the options nest_strip refuses.
SheetNest nest_sheets(const SheetProblem& problem, const StripNestOptions& options = {});

}  // namespace blankflat
