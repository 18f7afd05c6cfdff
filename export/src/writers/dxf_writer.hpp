#pragma once
// The DXF writer with the header's extents given, for drawings whose extents are not their
// entities' bounding box.

#include <Eigen/Core>
#include <iosfwd>
#include <utility>

#include "export/drawing.hpp"
#include "export/dxf.hpp"

namespace blankflat {

/// write_dxf(out, drawing, version) with `extents` (min, max) for $EXTMIN/$EXTMAX, the view,
/// the layouts and the linetypes' period: the blanks' leave their labels out, as they always
/// have (non-finite extents are written as zero).
void write_dxf(std::ostream& out, const Drawing& drawing, DxfVersion version,
               const std::pair<Eigen::Vector2d, Eigen::Vector2d>& extents);

}  // namespace blankflat
