#include "nest/nest_strip.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>

#include "core/error.hpp"
#include "core/two_threads.hpp"
#include "packer.hpp"

namespace blankflat {

using namespace nest_detail;

namespace {

// Far enough to the right for any strip a search makes (see choose_scale).
constexpr cInt kFar = cInt(1) << 29;

}  // namespace

StripNest nest_strip(const StripProblem& problem, const StripNestOptions& options) {
  const auto t0 = Clock::now();
  check_nest_options(options);
  if (options.spacing >= problem.width)
    throw Error("the spacing is not below the strip's width: no part fits", ErrorCode::bad_option);
  double row = 0.0;
  for (const StripItem& item : problem.items) {
    const Box2 box = bounding_box(item.shape.outer);
    row += item.demand * 2.0 * (box.hi - box.lo).norm();
  }
  const double scale = choose_scale(problem.items, std::max(problem.width, row));
  const double spacing = options.spacing * scale;
  const Frame strip{0, kFar, 0, static_cast<cInt>(std::floor(problem.width * scale))};
  {
    const Packer check(problem.items, scale, spacing, options.in_holes);
    for (size_t i = 0; i < problem.items.size(); ++i)
      if (!check.fits(static_cast<int>(i), strip))
        throw Error("item " + std::to_string(problem.items[i].id) +
                        " fits the strip's width at none of its allowed rotations",
                    ErrorCode::bad_option);
  }
  const auto deadline = deadline_after(t0, options.time_limit_seconds);
  std::mutex mutex;
  std::vector<Spot> best_spots;
  cInt best_length = std::numeric_limits<cInt>::max();
  long evaluations = 0;
  const auto search = [&](unsigned seed) {
    Packer packer(problem.items, scale, spacing, options.in_holes);
    const auto place = [&](const std::vector<int>& order, std::vector<Spot>& placed, size_t from) {
      placed.resize(from);
      for (size_t k = from; k < order.size(); ++k) {
        // The strip's far corners are always free: a copy always has a place.
        std::optional<Spot> spot = packer.place_one(order[k], strip, placed);
        placed.push_back(spot ? *spot : Spot{order[k], 0, IntPoint(kFar, 0)});
      }
      cInt length = 0;
      for (const Spot& s : placed) length = std::max(length, packer.right_of(s));
      return length;
    };
    const auto offer = [&](cInt length, const std::vector<Spot>& found, long tried) {
      const std::lock_guard<std::mutex> lock(mutex);
      evaluations += tried;
      if (length >= best_length) return;
      best_length = length;
      best_spots = found;
      if (options.progress) {
        StripProgress progress;
        progress.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
        progress.length = static_cast<double>(length) / scale;
        progress.density = problem.item_area() / (progress.length * problem.width);
        progress.evaluations = evaluations;
        options.progress(progress);
      }
    };
    improve_order<Spot>(largest_first(problem.items), deadline, seed, place, offer);
  };
  run_beside(
      options.two_threads, [&] { search(options.seed); }, [&] { search(options.seed + 1); });

  StripNest nest;
  for (const Spot& s : best_spots) {
    Placement p;
    p.item = s.item;
    p.rotation_deg = problem.items[s.item].rotations_deg[s.rotation];
    p.offset = Eigen::Vector2d(static_cast<double>(s.at.X), static_cast<double>(s.at.Y)) / scale;
    for (const Eigen::Vector2d& q : problem.items[s.item].shape.outer)
      nest.length = std::max(nest.length, (turned(q, p.rotation_deg) + p.offset).x());
    nest.placements.push_back(p);
  }
  nest.density = nest.length > 0 ? problem.item_area() / (nest.length * problem.width) : 0.0;
  nest.evaluations = evaluations;
  nest.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return nest;
}

void check_nest_options(const StripNestOptions& options) {
  if (!(options.time_limit_seconds >= 0) || !std::isfinite(options.time_limit_seconds))
    throw Error("the time limit must be 0 s or more", ErrorCode::bad_option);
  if (!(options.spacing >= 0) || !std::isfinite(options.spacing))
    throw Error("the spacing must be 0 or more", ErrorCode::bad_option);
}

}  // namespace blankflat
