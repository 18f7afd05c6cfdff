#pragma once
// DXF output of blanks for CAM and die-layout CAD, written directly (no DXF library).

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "export/contours.hpp"

namespace blankflat {

enum class DxfVersion {
  r2000,  ///< AC1015: closed LWPOLYLINEs with bulges, CIRCLEs, handles and layouts
  r12,    ///< AC1009: closed POLYLINE/VERTEX/SEQEND with bulges, CIRCLEs, for older CAM
};

struct DxfOptions {
  DxfVersion version = DxfVersion::r2000;
  bool notes = false;      ///< TEXT on layer NOTES below each blank: name, thickness, area
  std::string part_name;   ///< for the notes
  double thickness = 0.0;  ///< sheet thickness for the notes, mm; 0 leaves it out
};

/// Writes the blanks at 1:1 in millimetres ($INSUNITS 4, $MEASUREMENT 1): outer contours on
/// layer OUTLINE, inner contours on HOLES (true circles as CIRCLE), feature lines on FEATURES
/// (open polylines), notes on NOTES; nothing on layer 0, never a SPLINE. The header carries
/// the extents and the tables a CAM reader expects for the version (VPORT, LTYPE, LAYER,
/// STYLE, APPID, ...); R2000 adds handles, $HANDSEED, block records and layouts.
void write_dxf(std::ostream& out, const std::vector<Blank>& blanks, const DxfOptions& options = {});

/// The same, to `path` through write_file_atomically. Throws Error when it cannot be written.
void write_dxf(const std::filesystem::path& path, const std::vector<Blank>& blanks,
               const DxfOptions& options = {});

}  // namespace blankflat
