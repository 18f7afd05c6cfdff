#pragma once
// The placement engine the strip and the sheet nesters share: the items' polygons in integer
// units at each allowed rotation, their no-fit polygons, one copy placed bottom-left in a
// rectangle among copies placed before, decided by exact predicates; and the search over the
// order the copies are placed in.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <optional>
#include <polyclipping/clipper.hpp>
#include <random>
#include <unordered_map>
#include <vector>

#include "nest/strip.hpp"

namespace blankflat::nest_detail {

using ClipperLib::cInt;
using ClipperLib::IntPoint;
using ClipperLib::Path;
using ClipperLib::Paths;
using Clock = std::chrono::steady_clock;

/// One item at one of its rotations in integer units: the polygon the search places (the part
/// itself when its points are whole units, else grown to hold it) and the part's own extent.
struct Form {
  Path outer;  ///< counter-clockwise
  /// clockwise, each shrunk as `outer` is grown; only holes a copy of some item could fit in
  Paths holes;
  cInt lo_x = 0, lo_y = 0, hi_x = 0, hi_y = 0;                        ///< the box of `outer`
  double part_lo_x = 0, part_lo_y = 0, part_hi_x = 0, part_hi_y = 0;  ///< the part's, in units
  bool whole = false;  ///< the part's turned points are whole units: `outer` is the part
};

/// Where one copy went: the item, the index of its rotation, its offset in units.
struct Spot {
  int item = 0, rotation = 0;
  IntPoint at;
};

/// A rectangle of the plane in units that the parts themselves must stay inside.
struct Frame {
  cInt x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
};

/// A power of two that keeps every coordinate a search meets within 2^28 units (Clipper's fast
/// range, with room for the Minkowski sums; offsets of whole units exact as doubles): `most` is
/// the largest extent in the problem's units, the strip or sheet and every copy in a row.
double choose_scale(const std::vector<StripItem>& items, double most);

/// Every copy of the items (their indices, each `demand` times), largest area first, ties in
/// the items' order: the order a search starts from.
std::vector<int> largest_first(const std::vector<StripItem>& items);

/// `seconds` after t0.
Clock::time_point deadline_after(Clock::time_point t0, double seconds);

class Packer {
 public:
  /// `spacing` in units. Without spacing a part whose turned points are all whole units is
  /// placed as it is, so parts can touch exactly; any other part is grown by half the spacing
  /// and one unit more (for the rounding), with mitred corners (limit 2) that hold it whole,
  /// its holes shrunk by as much. With `in_holes` the parts' holes take other parts.
  Packer(const std::vector<StripItem>& items, double scale, double spacing, bool in_holes);

  const Form& form(int item, int rotation) const { return forms_[item][rotation]; }
  int rotations(int item) const { return static_cast<int>(forms_[item].size()); }

  /// Whether some rotation of the item fits in the frame with nothing else there.
  bool fits(int item, const Frame& frame) const;

  /// The best offset of a copy of `item` in `frame` among the `placed` there: the corner of
  /// its free region whose right edge is leftmost, then lowest, over its rotations; none when
  /// it fits nowhere.
  std::optional<Spot> place_one(int item, const Frame& frame, const std::vector<Spot>& placed);

  /// The rightmost x of the copy's part, in units, rounded up.
  cInt right_of(const Spot& s) const;

 private:
  struct InnerFit {
    cInt x0, x1, y0, y1;
    bool empty() const { return x0 > x1 || y0 > y1; }
  };
  InnerFit inner_fit(const Form& f, const Frame& frame) const;
  bool is_free(const IntPoint& q, const Form& f, const InnerFit& fit,
               const std::vector<Spot>& placed) const;
  const Paths& no_fit(int a, int ra, int b, int rb);
  Paths inner_fit_of_hole(const Path& hole, const Path& minus_b) const;
  const Paths& shrunk_no_fit(int a, int ra, int b, int rb);

  std::vector<std::vector<Form>> forms_;
  std::unordered_map<std::uint64_t, Paths> no_fit_, shrunk_;
};

/// Improves the order copies are placed in by swapping two copies of different items, a swap
/// kept when the cost does not rise (costs compare with <), until `deadline` (at least one
/// placement is made; only that one when all copies are of one item). `place(order, state, from)`
/// places the copies from position `from` on, `state` holding those before it, and returns the
/// cost; `offer(cost, state, tried)` hears every cost that fell, with the placements tried since
/// its last call. State is a vector of per-copy records.
template <class Record, class Place, class Offer>
void improve_order(std::vector<int> order, Clock::time_point deadline, unsigned seed,
                   const Place& place, const Offer& offer) {
  std::mt19937 random(seed);
  std::vector<Record> state, trial;
  auto cost = place(order, state, size_t{0});
  long tried = 1;
  offer(cost, state, tried);
  tried = 0;
  const int n = static_cast<int>(order.size());
  std::uniform_int_distribution<int> pick(0, std::max(n - 1, 0));
  // Copies of one item only: every order is the same, so the first is the answer.
  const bool one_item =
      std::all_of(order.begin(), order.end(), [&](int i) { return i == order[0]; });
  while (n > 1 && !one_item && Clock::now() < deadline) {
    int i = pick(random), j = pick(random);
    if (order[i] == order[j]) continue;
    if (i > j) std::swap(i, j);
    std::swap(order[i], order[j]);
    trial.assign(state.begin(), state.begin() + i);
    const auto trial_cost = place(order, trial, static_cast<size_t>(i));
    ++tried;
    if (!(cost < trial_cost)) {
      const bool lower = trial_cost < cost;
      cost = trial_cost;
      state.swap(trial);
      if (lower) {
        offer(cost, state, tried);
        tried = 0;
      }
    } else {
      std::swap(order[i], order[j]);
    }
  }
  offer(cost, state, tried);
}

}  // namespace blankflat::nest_detail
