#pragma once
// Internal to export/: Douglas-Peucker simplification of closed polylines, for the sketch and
// the batch index's thumbnails.

#include <Eigen/Core>
#include <vector>

namespace blankflat::export_detail {

using Polyline = std::vector<Eigen::Vector2d>;

/// A closed polyline within `tolerance` of `points`, split at the point farthest from the
/// first; both halves keep their farthest point, so even a coarse circle stays a quadrilateral.
Polyline simplify_closed(const Polyline& points, double tolerance);

/// simplify_closed with the tolerance raised until at most `max_points` remain.
Polyline simplify_to(const Polyline& points, double tolerance, int max_points);

}  // namespace blankflat::export_detail
