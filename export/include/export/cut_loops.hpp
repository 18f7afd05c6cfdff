#pragma once
// The closed contours a drawing's cut geometry makes: what a cutter cuts out of a foreign DXF,
// whether it draws closed polylines or a soup of lines and arcs.

#include <vector>

#include "export/contour.hpp"
#include "export/drawing.hpp"

namespace blankflat {

/// One closed contour of cut geometry and the entities it is made of.
struct CutLoop {
  Contour contour;            ///< closed, turning either way
  int layer = 0;              ///< its first entity's layer
  int colour = 0;             ///< its first entity's own colour (0: the layer's)
  std::vector<int> entities;  ///< indices into Drawing::entities, in order along the contour
};

/// The closed contours of the drawing's lines and curves drawn continuous (their own style, or
/// else their layer's): closed polylines and circles as they are; open lines, arcs and
/// polylines chained end to end where their ends meet within `tolerance` (mm), reversed where
/// needed. Pieces that close no loop are left out: those with a loose end, a second copy of a
/// line or arc, and what remains of a chain that ends at a junction of three or more ends once
/// its loops are taken (at a junction the chain goes on along the first piece in drawing order).
/// The same drawing gives the same loops, ordered by their first entity.
std::vector<CutLoop> cut_loops(const Drawing& drawing, double tolerance);

}  // namespace blankflat
