#include "nest/nest_sheets.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <utility>

#include "core/error.hpp"
#include "core/two_threads.hpp"
#include "packer.hpp"

namespace blankflat {

using namespace nest_detail;

namespace {

// One copy's outcome: where it went and on which sheet (of which size), or sheet -1.
struct Record {
  Spot spot;
  int sheet = -1, stock = -1;
};

// Fewest sheets, then the least length of the last one used.
using Cost = std::pair<int, cInt>;

}  // namespace

SheetNest nest_sheets(const SheetProblem& problem, const StripNestOptions& options) {
  const auto t0 = Clock::now();
  check_nest_options(options);
  if (problem.stock.empty())
    throw Error("no stock sheet size is given: give at least one", ErrorCode::bad_option);
  if (!(problem.margin >= 0) || !std::isfinite(problem.margin))
    throw Error("the margin must be 0 or more", ErrorCode::bad_option);
  double most = 0.0;
  for (const StockSheet& sheet : problem.stock) {
    if (!(sheet.length > 0) || !(sheet.width > 0) || !std::isfinite(sheet.length) ||
        !std::isfinite(sheet.width))
      throw Error("a stock sheet's length and width must be above 0", ErrorCode::bad_option);
    if (2 * problem.margin >= std::min(sheet.length, sheet.width))
      throw Error("the margins leave a sheet no room for parts", ErrorCode::bad_option);
    if (options.spacing >= std::min(sheet.length, sheet.width))
      throw Error("the spacing is not below a sheet's size: no part fits", ErrorCode::bad_option);
    most = std::max({most, sheet.length, sheet.width});
  }
  const double scale = choose_scale(problem.items, most);
  const double spacing = options.spacing * scale;
  std::vector<Frame> frames;
  for (const StockSheet& sheet : problem.stock)
    frames.push_back({static_cast<cInt>(std::ceil(problem.margin * scale)),
                      static_cast<cInt>(std::floor((sheet.length - problem.margin) * scale)),
                      static_cast<cInt>(std::ceil(problem.margin * scale)),
                      static_cast<cInt>(std::floor((sheet.width - problem.margin) * scale))});
  // Per item, the first size it fits alone; -1 for none.
  std::vector<int> first_stock(problem.items.size(), -1);
  {
    const Packer check(problem.items, scale, spacing, options.in_holes);
    for (size_t i = 0; i < problem.items.size(); ++i)
      for (size_t k = 0; k < frames.size() && first_stock[i] < 0; ++k)
        if (check.fits(static_cast<int>(i), frames[k])) first_stock[i] = static_cast<int>(k);
  }

  std::vector<double> area;
  for (const StripItem& item : problem.items) area.push_back(shape_area(item.shape));
  const auto deadline = deadline_after(t0, options.time_limit_seconds);
  std::mutex mutex;
  std::vector<Record> best;
  Cost best_cost{std::numeric_limits<int>::max(), 0};
  long evaluations = 0;
  const auto search = [&](unsigned seed) {
    Packer packer(problem.items, scale, spacing, options.in_holes);
    std::vector<std::vector<Spot>> on;  // per sheet, its spots
    std::vector<int> size_of;           // per sheet, its stock index
    const auto place = [&](const std::vector<int>& order, std::vector<Record>& records,
                           size_t from) {
      records.resize(from);
      on.clear();
      size_of.clear();
      for (const Record& r : records) {
        if (r.sheet < 0) continue;
        if (r.sheet >= static_cast<int>(on.size())) {
          on.resize(static_cast<size_t>(r.sheet) + 1);
          size_of.resize(static_cast<size_t>(r.sheet) + 1, r.stock);
        }
        on[static_cast<size_t>(r.sheet)].push_back(r.spot);
      }
      for (size_t k = from; k < order.size(); ++k) {
        const int item = order[k];
        Record record;
        record.spot.item = item;
        if (first_stock[item] >= 0) {
          for (size_t s = 0; s < on.size() && record.sheet < 0; ++s)
            if (std::optional<Spot> spot = packer.place_one(item, frames[size_of[s]], on[s]))
              record = {*spot, static_cast<int>(s), size_of[s]};
          if (record.sheet < 0) {
            on.emplace_back();
            size_of.push_back(first_stock[item]);
            // Alone on a sheet it fits: first_stock says so.
            if (std::optional<Spot> spot =
                    packer.place_one(item, frames[first_stock[item]], on.back()))
              record = {*spot, static_cast<int>(on.size()) - 1, first_stock[item]};
          }
          if (record.sheet >= 0) on[static_cast<size_t>(record.sheet)].push_back(record.spot);
        }
        records.push_back(record);
      }
      cInt last = 0;
      if (!on.empty())
        for (const Spot& s : on.back()) last = std::max(last, packer.right_of(s));
      return Cost{static_cast<int>(on.size()), last};
    };
    const auto offer = [&](const Cost& cost, const std::vector<Record>& found, long tried) {
      const std::lock_guard<std::mutex> lock(mutex);
      evaluations += tried;
      if (!(cost < best_cost)) return;
      best_cost = cost;
      best = found;
      if (!options.progress) return;
      StripProgress progress;
      progress.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      progress.sheets = cost.first;
      progress.length = static_cast<double>(cost.second) / scale;
      double placed = 0.0, stock = 0.0;
      std::vector<bool> counted(static_cast<size_t>(cost.first), false);
      for (const Record& r : found) {
        if (r.sheet < 0) continue;
        placed += area[static_cast<size_t>(r.spot.item)];
        if (counted[static_cast<size_t>(r.sheet)]) continue;
        counted[static_cast<size_t>(r.sheet)] = true;
        stock += problem.stock[static_cast<size_t>(r.stock)].length *
                 problem.stock[static_cast<size_t>(r.stock)].width;
      }
      progress.density = stock > 0 ? placed / stock : 0.0;
      progress.evaluations = evaluations;
      options.progress(progress);
    };
    improve_order<Record>(largest_first(problem.items), deadline, seed, place, offer);
  };
  run_beside(
      options.two_threads, [&] { search(options.seed); }, [&] { search(options.seed + 1); });

  SheetNest nest;
  for (const Record& r : best) {
    if (r.sheet < 0) {
      nest.unplaced.push_back(r.spot.item);
      continue;
    }
    if (r.sheet >= static_cast<int>(nest.sheets.size())) {
      nest.sheets.resize(static_cast<size_t>(r.sheet) + 1, r.stock);
      nest.utilisation.resize(static_cast<size_t>(r.sheet) + 1, 0.0);
    }
    SheetPlacement p;
    p.item = r.spot.item;
    p.sheet = r.sheet;
    p.rotation_deg = problem.items[r.spot.item].rotations_deg[r.spot.rotation];
    p.offset =
        Eigen::Vector2d(static_cast<double>(r.spot.at.X), static_cast<double>(r.spot.at.Y)) / scale;
    nest.placements.push_back(p);
    const StockSheet& sheet = problem.stock[static_cast<size_t>(r.stock)];
    nest.utilisation[static_cast<size_t>(r.sheet)] +=
        area[static_cast<size_t>(r.spot.item)] / (sheet.length * sheet.width);
  }
  nest.evaluations = evaluations;
  nest.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return nest;
}

}  // namespace blankflat
