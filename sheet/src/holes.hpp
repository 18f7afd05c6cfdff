#pragma once
// Hole loops of a sheet: how to tell a hole from an outer contour or a tube end, closing tiny
// gaps, and filling holes with CGAL for the solve (internal to prepare_sheets).

#include <vector>

#include "sheet_work.hpp"

namespace blankflat::sheet_detail {

/// Total Gaussian curvature of the disk that would close `loop`, by Gauss-Bonnet: 2 pi plus the
/// loop's geodesic turning seen from the sheet, sum over its vertices of (pi - theta_v), where
/// theta_v is the sheet's angle at v (`angle_sum`). It is 0 for a hole in a plane, cylinder or
/// cone (and small for a hole in a gently curved panel), 2 pi for the end of a tube,
/// 2 pi (1 - sin a) for the small end of a cone band of half-angle a, and about 4 pi for the
/// outer contour of a nearly flat sheet.
double enclosed_curvature(const std::vector<double>& angle_sum, const std::vector<int>& loop);

/// Length of a closed vertex loop, mm.
double loop_length(const SheetWork& w, const std::vector<int>& loop);

/// Closes every loop shorter than `min_length` (mm) with a fan of ordinary triangles tagged
/// like the triangle beside the loop: such loops are tessellation gaps, not holes.
/// Returns how many loops were closed.
int close_short_loops(SheetWork& w, const std::vector<std::vector<int>>& loops, double min_length);

/// Fills each loop (a hole: the sheet on its left) with CGAL's triangulate, refine and fair:
/// the patch's vertex density follows the surrounding triangles and its interior is faired
/// with tangent continuity, so it continues the surface smoothly. The loop's vertices are kept
/// as they are; added triangles are tagged kFillerTag, added vertices have source -1.
/// `w` must be manifold (split_vertices). Returns how many triangles were added.
int fill_holes(SheetWork& w, const std::vector<std::vector<int>>& loops);

}  // namespace blankflat::sheet_detail
