#pragma once
// Reading ASCII DXF drawings (R12, R2000 and later: blankflat's own, ezdxf's, SolidWorks' and
// Inventor's flat patterns) into a Drawing.

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "export/drawing.hpp"

namespace blankflat {

struct DxfRead {
  Drawing drawing;
  /// What was left out, one line per kind and count, sorted: "3 SPLINE", "1 LINE in paper
  /// space", ...; empty when everything was read.
  std::vector<std::string> skipped;
};

/// Reads the LAYER table (name, colour, linetype; a layer switched off keeps its colour) and
/// the model space's LINE, ARC, CIRCLE, LWPOLYLINE, 2-D POLYLINE (VERTEX ... SEQEND) and TEXT
/// entities with their layer, linetype and colour. Arcs are open curves of one bulge, circles
/// circle_contour's (counter-clockwise); entities drawn from below (extrusion 0,0,-1) are
/// mirrored into the plane as seen from above. Linetypes BYLAYER (or none) are by_layer, names
/// starting CENTER center, DASHED or HIDDEN dashed, any other continuous. An entity on a layer
/// the table lacks adds it (colour 7, continuous). Coordinates, radii and text heights are
/// scaled to millimetres by $INSUNITS (inch, foot, cm, m, ...; none or 0: millimetres). Other
/// entities (INSERT, SPLINE, ELLIPSE, MTEXT, ...), 3-D polylines and meshes, entities in paper
/// space, out of the drawing's plane, degenerate or with a number beyond 1e9 (in drawing
/// units) are skipped and counted.
/// Throws Error (unreadable) naming the file when it cannot be opened, is empty, is a binary
/// DXF, has no ENTITIES section, is cut short, or holds a malformed group code or a number
/// that is none where one is due (line ends CRLF or LF, and spaces around codes and numbers,
/// are all fine).
DxfRead read_dxf(const std::filesystem::path& path);

/// The same from a stream; `name` is the file's name in the messages.
DxfRead read_dxf(std::istream& in, const std::string& name);

}  // namespace blankflat
