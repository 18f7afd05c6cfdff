#pragma once
// The blanks `blankflat nest` packs: read from the output folders of flatten and batch (each
// part's DXF beside its report) or from DXF files, each cut into the pieces it draws.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "export/drawing.hpp"
#include "nest/shape.hpp"

namespace blankflat::app {

/// One blank to nest: one closed outer contour of a part's DXF, with its holes and what the
/// drawing has inside it.
struct NestBlank {
  std::string part;              ///< the part's name: its report's, else the DXF's stem
  std::filesystem::path dxf;     ///< the part's own DXF
  int piece = 0;                 ///< which outer contour of that DXF, from 0
  int quantity = 1;              ///< copies wanted
  double thickness = 0.0;        ///< sheet thickness, mm; 0 when not known
  std::string material;          ///< empty when not known
  bool grain_known = false;      ///< the DXF's +X is the sheet's rolling direction
  std::vector<double> bend_deg;  ///< each bend line's direction, degrees in [0, 180)
  Shape shape;                   ///< outer and holes in the DXF's frame, mm
  Drawing cut;                   ///< the outer contour and the holes, on their layers
  Drawing marks;                 ///< everything else drawn inside the outer contour
};

struct NestInputOptions {
  int quantity = 1;        ///< copies of each DXF file; of each part of a folder, times its count
  double thickness = 0.0;  ///< for DXF files, mm; 0: not known
  double join_tolerance = 0.01;  ///< mm: ends nearer than this meet, chaining lines and arcs
  /// mm: arcs become chords this near them in `shape`. Coarser than the drawing: the nester's
  /// time grows with the points, and the spacing grows by it (run_nest) to keep the arcs clear.
  double chord_tolerance = 0.1;
};

struct NestInputs {
  std::vector<NestBlank> blanks;
  std::vector<std::string> warnings;  ///< entities skipped
  double chord_tolerance = 0.1;       ///< how near the shapes' chords are to their arcs, mm
};

/// The blanks of `inputs`: DXF files, and folders searched (recursively) for part reports
/// (<stem>.json with a `blank`) beside their <stem>.dxf; a folder's parts take their thickness,
/// material, quantity and rolling direction (settings.orientation "direction") from their
/// reports.
/// In each DXF the cut geometry (continuous lines, arcs, polylines and circles, chained where
/// ends meet) is nested by depth: an outermost contour is a blank, the contours just inside it
/// its holes, a contour inside a hole a blank again. Entities outside every blank (notes below
/// it) are left out. Bend lines are the LINEs drawn in a CENTER linetype. Throws Error
/// (unreadable) for a missing input, a folder with no blanks, a DXF that cannot be read or
/// draws no closed contour; (bad_option) for a quantity below 1 or a negative thickness.
NestInputs read_nest_inputs(const std::vector<std::filesystem::path>& inputs,
                            const NestInputOptions& options = {});

}  // namespace blankflat::app
