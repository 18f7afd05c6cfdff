#pragma once
// Strip packing by no-fit polygons: each part placed at the lowest-leftmost point where it
// touches but does not overlap the parts placed before it (a vertex of the strip's free region
// for it, which the parts' no-fit polygons bound), in an order searched within a time limit.

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "nest/strip.hpp"

namespace blankflat {

/// Where one copy of an item goes: its shape turned by rotation_deg about its own origin,
/// then moved by offset (see placed() in nest/shape.hpp).
struct Placement {
  int item = 0;  ///< index into StripProblem::items
  double rotation_deg = 0.0;
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
};

struct StripNest {
  std::vector<Placement> placements;  ///< one per copy, every copy of every item
  double length = 0.0;                ///< the strip used: the largest x of any placed point
  double density = 0.0;               ///< item area / (length x width)
  double seconds = 0.0;               ///< the search's wall-clock time
  long evaluations = 0;               ///< placement orders tried, over both searches
};

/// The best nest so far. On sheets: `sheets` used, `length` used of the last, and `density` the
/// placed parts' area over the sheets' area.
struct StripProgress {
  double seconds = 0.0, length = 0.0, density = 0.0;
  long evaluations = 0;
  int sheets = 0;
};

struct StripNestOptions {
  /// The search stops after this many seconds, keeping the best nest found; the first nest
  /// (largest parts first) is always finished.
  double time_limit_seconds = 60.0;
  /// Least gap between two parts, in the problem's units.
  double spacing = 0.0;
  /// Parts placed inside other parts' holes (keeping the spacing to the hole's contour too).
  bool in_holes = true;
  /// Two searches side by side from different seeds (both cores), the better nest kept.
  bool two_threads = true;
  unsigned seed = 1;
  /// Called whenever the best nest so far improves, from either search's thread, one call
  /// at a time.
  std::function<void(const StripProgress&)> progress;
};

/// Packs every copy of every item into the strip of the problem's width, from x = 0, for the
/// least length. A copy is placed at the corner of its free region (the strip's inner-fit
/// rectangle less the no-fit polygons of the copies placed before it) whose right edge is
/// leftmost, then lowest, over its allowed rotations; the order of the copies starts largest
/// area first and is improved by swapping pairs, a swap kept when the strip gets no longer.
/// Geometry is in integer units (the problem's times a power of two, so that every offset is
/// an exact double). Without spacing a part whose turned points are whole units is placed as
/// it is, touching others exactly; any other part is grown by half the spacing and a unit, so
/// the parts as placed in doubles keep the spacing (the strip's edges keep none). With
/// in_holes, an item's holes are pockets of its no-fit polygons (where the other part lies
/// inside the hole), so parts go into holes wherever bottom-left finds them. Throws Error
/// (bad_option) for a negative or non-finite time limit or spacing, a spacing not below the width,
/// or an item that fits the width at none of its rotations.
StripNest nest_strip(const StripProblem& problem, const StripNestOptions& options = {});

/// Throws Error (bad_option) for a negative or non-finite time limit or spacing.
void check_nest_options(const StripNestOptions& options);

}  // namespace blankflat
