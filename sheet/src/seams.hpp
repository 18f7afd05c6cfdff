#pragma once
// Seams: cutting a sheet that is closed around an axis (a tube, a cone band) open from one of
// its end loops to the other, so that it flattens in one piece (internal to prepare_sheets).

#include <vector>

#include "sheet/sheet.hpp"
#include "sheet_work.hpp"

namespace blankflat::sheet_detail {

/// Cuts `w` open along a seam from loop `from` to loop `to` (vertex loops of w's boundary);
/// the two loops become one. The seam avoids every other boundary loop. A straight seam is the
/// section of the sheet by the plane through a start vertex a on `from`, the closest point of
/// `to`, and the sheet's normal at a: on a cylinder or cone that plane holds the axis, so the
/// seam is a generator and flattens to a straight line. Triangles crossed by it are split
/// (new vertices lie on existing edges, so the surface does not move). `w` must be manifold.
/// Returns how the seam was found, and the seam's vertices (from -> to) in `path` when given.
/// Throws Error when no path joins the loops without crossing another boundary.
SeamSource cut_seam(SheetWork& w, const std::vector<int>& from, const std::vector<int>& to,
                    std::vector<int>* path = nullptr);

}  // namespace blankflat::sheet_detail
