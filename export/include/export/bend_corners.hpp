#pragma once
// Closed corners of a blank: where two bends meet without a relief cut.

#include "export/blanks.hpp"

namespace blankflat {

/// Where two bends of `blank` meet at a closed corner (the part has no relief cut there), their
/// developed ends run from each flange's end into a narrow slit whose tip is the corner of the
/// face between the bends. No shop cuts that slit: sheet-metal CAD draws the corner as the two
/// flange ends' lines extended until they meet, and so does this. Each such corner of the
/// outline is recognised by its shape alone: a vertex at a corner of the two bend zones'
/// overlap, reached from both flange ends by runs that stay inside one bend zone each, between
/// two straight flange ends whose lines meet inside the overlap. The run is replaced by the two
/// extended flange ends, the two bend lines reach the new corner, and blank.closed_corners
/// counts it. A corner is left as it was when the result would not pass check_blank().
/// Needs the bend lines (locate_bend_lines); `tolerance` (mm) is the contours' chordal one.
void close_bend_corners(Blank& blank, double tolerance);

}  // namespace blankflat
