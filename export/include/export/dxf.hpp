#pragma once
// DXF output of blanks and drawings for CAM and die-layout CAD, written directly (no DXF
// library).

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "export/bend_lines.hpp"
#include "export/blanks.hpp"
#include "export/drawing.hpp"
#include "export/layers.hpp"

namespace blankflat {

enum class DxfVersion {
  r2000,  ///< AC1015: closed LWPOLYLINEs with bulges, CIRCLEs, handles and layouts
  r12,    ///< AC1009: closed POLYLINE/VERTEX/SEQEND with bulges, CIRCLEs, for older CAM
};

struct DxfOptions {
  DxfVersion version = DxfVersion::r2000;
  bool notes = false;      ///< TEXT below each blank: name, thickness, area
  std::string part_name;   ///< for the notes
  double thickness = 0.0;  ///< sheet thickness for the notes, mm; 0 leaves it out
  DrawingContent content;  ///< bend lines and labels, face lines, centre marks
  LayerSet layers = blankflat_layers();
};

/// Writes the blanks at 1:1 in millimetres ($INSUNITS 4, $MEASUREMENT 1), each entity on its
/// role's layer: outer contours and inner contours as closed polylines (true circles as
/// CIRCLE); bend centre lines as LINEs in linetype CENTER (defined in the LTYPE table, on the
/// up and down layers), bend tangent lines as open polylines in DASHED, face lines as open
/// polylines, centre marks as two LINEs, notes and bend labels as TEXT. Nothing goes on layer 0,
/// never a SPLINE. The header carries the extents and the tables a CAM reader expects for the
/// version (VPORT, LTYPE, LAYER, STYLE, APPID, ...); R2000 adds handles, $HANDSEED, block
/// records and layouts. This is the Drawing of the blanks written as below, with the extents
/// of the outer contours and the notes (labels may stand out of them).
void write_dxf(std::ostream& out, const std::vector<Blank>& blanks, const DxfOptions& options = {});

/// The same, to `path` through write_file_atomically. Throws Error when it cannot be written.
void write_dxf(const std::filesystem::path& path, const std::vector<Blank>& blanks,
               const DxfOptions& options = {});

/// Writes `drawing` at 1:1 in millimetres ($INSUNITS 4, $MEASUREMENT 1): its layers in order
/// (layer 0 first when it has none), each entity as itself (lines as LINE, circles as CIRCLE,
/// other curves as LWPOLYLINE, or POLYLINE/VERTEX/SEQEND in R12, texts as TEXT) with its own
/// linetype and colour where it has one. The center and dashed styles are the linetypes CENTER
/// and DASHED, with a period and a suffix (CENTER2, DASHEDTINY, ...) that suit the drawing's
/// size, its bounding box, which the header's extents give; the header and tables are those
/// of write_dxf for blanks. Layer names and texts are written as they are, so they must be as a
/// DXF file holds them (one line each).
void write_dxf(std::ostream& out, const Drawing& drawing, DxfVersion version = DxfVersion::r2000);

/// The same, to `path` through write_file_atomically. Throws Error when it cannot be written.
void write_dxf(const std::filesystem::path& path, const Drawing& drawing,
               DxfVersion version = DxfVersion::r2000);

}  // namespace blankflat
