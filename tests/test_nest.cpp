// nest/: strip packing checked against ground truth that is not the nester's: packings whose
// optimum is known by hand (squares, rectangles that fill the strip), every ESICUP instance
// packed and checked by exact polygon arithmetic, the checker's own faults on nests built by
// hand (with a part in another's hole), and each bad input refused.

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "nest/check.hpp"
#include "nest/nest_sheets.hpp"
#include "nest/nest_strip.hpp"
#include "nest/strip.hpp"
#include "support.hpp"

using namespace blankflat;
using blankflat::test::error_of;
namespace fs = std::filesystem;

namespace {

Ring rectangle(double w, double h, double x = 0.0, double y = 0.0) {
  return {{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}};
}

StripItem item(int id, Ring outer, int demand, std::vector<double> rotations = {0.0}) {
  StripItem it;
  it.id = id;
  it.shape.outer = std::move(outer);
  it.demand = demand;
  it.rotations_deg = std::move(rotations);
  return it;
}

StripNestOptions quick(double seconds = 0.5, double spacing = 0.0) {
  StripNestOptions o;
  o.time_limit_seconds = seconds;
  o.spacing = spacing;
  return o;
}

std::string lines(const std::vector<std::string>& faults) {
  std::string out;
  for (const std::string& fault : faults) out += fault + "\n";
  return out;
}

fs::path write_file(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

}  // namespace

TEST_CASE("nest: four unit squares fill a strip 2 wide in a length of 2", "[nest]") {
  StripProblem p;
  p.width = 2.0;
  p.items = {item(0, rectangle(1, 1), 4)};
  const StripNest nest = nest_strip(p, quick());
  CHECK(strip_nest_faults(p, nest).empty());
  REQUIRE(nest.placements.size() == 4);
  // Each part grows by two units of 2^-k in the search: far below a micrometre here.
  CHECK(nest.length == Approx(2.0).margin(1e-5));
  CHECK(nest.density == Approx(1.0).margin(1e-5));
}

TEST_CASE("nest: rectangles turned a quarter fill the strip, unturned they cannot", "[nest]") {
  // Three 1 x 2 rectangles, area 6, in a strip 2 wide: a length of 3 at best, whichever way
  // they stand. Two may turn; the third may only stand, then only lie.
  StripProblem p;
  p.width = 2.0;
  p.items = {item(0, rectangle(1, 2), 2, {0.0, 90.0}), item(1, rectangle(1, 2), 1)};
  const StripNest nest = nest_strip(p, quick());
  CHECK(strip_nest_faults(p, nest).empty());
  CHECK(nest.length == Approx(3.0).margin(1e-5));
  for (const Placement& placement : nest.placements)
    if (placement.item == 1) CHECK(placement.rotation_deg == 0.0);
  p.items[1].rotations_deg = {90.0};
  const StripNest turned = nest_strip(p, quick());
  CHECK(strip_nest_faults(p, turned).empty());
  CHECK(turned.length == Approx(3.0).margin(1e-5));
  for (const Placement& placement : turned.placements)
    if (placement.item == 1) CHECK(placement.rotation_deg == 90.0);
}

TEST_CASE("nest: every ESICUP instance packs without overlap, inside the strip", "[nest]") {
  const auto dir = test::nesting_data_dir();
  if (!dir) return;
  int instances = 0;
  for (const auto& entry : fs::directory_iterator(*dir)) {
    if (entry.path().extension() != ".json") continue;
    ++instances;
    const StripProblem p = read_strip_instance(entry.path());
    INFO(p.name);
    const StripNest nest = nest_strip(p, quick(1.0));
    const std::vector<std::string> faults = strip_nest_faults(p, nest);
    INFO(lines(faults));
    CHECK(faults.empty());
    CHECK(static_cast<int>(nest.placements.size()) == p.copies());
    // At least half the strip, in a second (the best known are 66-92 %).
    CHECK(nest.density > 0.5);
    CHECK(nest.density == Approx(p.item_area() / (nest.length * p.width)));
  }
  CHECK(instances == 13);
}

TEST_CASE("nest: free rotations and a spacing keep the nest exact", "[nest]") {
  const auto dir = test::nesting_data_dir();
  if (!dir) return;
  StripProblem p = read_strip_instance(*dir / "shapes0.json");
  for (StripItem& it : p.items) it.rotations_deg = {0.0, 30.0, 45.0, 135.0, 200.0};
  const StripNestOptions o = quick(1.0, 0.5);
  const StripNest nest = nest_strip(p, o);
  const std::vector<std::string> faults = strip_nest_faults(p, nest, o.spacing);
  INFO(lines(faults));
  CHECK(faults.empty());
  for (const Placement& placement : nest.placements) {
    const auto& allowed = p.items[static_cast<size_t>(placement.item)].rotations_deg;
    CHECK(std::find(allowed.begin(), allowed.end(), placement.rotation_deg) != allowed.end());
  }
}

TEST_CASE("nest: the checker finds each fault of a nest made by hand", "[nest]") {
  // A 10 x 10 frame with a 6 x 6 hole, and a 2 x 2 square.
  StripProblem p;
  p.width = 10.0;
  StripItem frame = item(0, rectangle(10, 10), 1);
  frame.shape.holes = {rectangle(6, 6, 2, 2)};
  p.items = {frame, item(1, rectangle(2, 2), 1, {0.0, 90.0})};
  StripNest nest;
  nest.length = 10.0;
  nest.placements = {{0, 0.0, {0, 0}}, {1, 0.0, {4, 4}}};
  CHECK(strip_nest_faults(p, nest).empty());  // inside the hole, clear of its contour
  nest.placements[1].offset = {7, 4};         // across the hole's edge
  CHECK(strip_nest_faults(p, nest).size() == 1);
  nest.placements[1].offset = {2, 2};  // in the hole, touching its corner: no overlap
  CHECK(strip_nest_faults(p, nest).empty());
  nest.placements[1] = {1, 45.0, {5, 5}};  // a rotation not allowed
  CHECK(strip_nest_faults(p, nest).size() == 1);
  nest.placements[1] = {1, 90.0, {11, 4}};  // turned about its origin: x 9 to 11, beyond length 10
  CHECK(strip_nest_faults(p, nest).size() == 2);  // outside the strip, and across the frame
  nest.placements.pop_back();                     // the square not placed
  CHECK(strip_nest_faults(p, nest).size() == 1);
  // Near but apart: a fault only with a spacing.
  nest.placements.push_back({1, 0.0, {2.3, 4.0}});  // 0.3 from the hole's edge
  CHECK(strip_nest_faults(p, nest).empty());
  CHECK(strip_nest_faults(p, nest, 0.5).size() == 1);
}

TEST_CASE("nest: a bad instance file is refused with a clear error", "[nest]") {
  const fs::path dir = test::scratch_dir("nest-bad");
  CHECK(error_of([&] { read_strip_instance(dir / "missing.json"); }).code() ==
        ErrorCode::unreadable);
  CHECK(error_of([&] { read_strip_instance(write_file(dir, "text.json", "not json")); }).code() ==
        ErrorCode::unreadable);
  CHECK(error_of([&] {
          read_strip_instance(write_file(dir, "form.json", "{\"items\": 3}"));
        }).code() == ErrorCode::unreadable);
  const auto instance = [&](const std::string& width, const std::string& demand,
                            const std::string& points) {
    return write_file(dir, "i.json",
                      "{\"name\": \"t\", \"strip_height\": " + width +
                          ", \"items\": [{\"id\": 7, \"demand\": " + demand +
                          ", \"allowed_orientations\": [0], \"shape\": {\"type\": "
                          "\"simple_polygon\", \"data\": " +
                          points + "}}]}");
  };
  const std::string square = "[[0,0],[1,0],[1,1],[0,1],[0,0]]";
  CHECK(read_strip_instance(instance("2", "3", square)).copies() == 3);
  struct Bad {
    std::string width, demand, points, says;
  };
  for (const Bad& bad : {Bad{"0", "1", square, "width"}, Bad{"2", "0", square, "demand below 1"},
                         Bad{"2", "1", "[[0,0],[1,0],[2,0]]", "no area"}}) {
    const Error e =
        error_of([&] { read_strip_instance(instance(bad.width, bad.demand, bad.points)); });
    CHECK(e.code() == ErrorCode::bad_option);
    CHECK_THAT(e.what(), Catch::Matchers::Contains(bad.says));
  }
}

TEST_CASE("nest: options out of range and a part wider than the strip are refused", "[nest]") {
  StripProblem p;
  p.width = 2.0;
  p.items = {item(0, rectangle(1, 1), 2)};
  StripNestOptions o = quick();
  o.time_limit_seconds = -1;
  CHECK(error_of([&] { nest_strip(p, o); }).code() == ErrorCode::bad_option);
  o = quick();
  o.spacing = 2.0;
  CHECK(error_of([&] { nest_strip(p, o); }).code() == ErrorCode::bad_option);
  p.items.push_back(item(5, rectangle(1, 3), 1, {0.0, 180.0}));  // 3 high at both turns
  const Error e = error_of([&] { nest_strip(p, quick()); });
  CHECK(e.code() == ErrorCode::bad_option);
  CHECK_THAT(e.what(), Catch::Matchers::Contains("item 5"));
  p.items.back().rotations_deg = {0.0, 90.0};  // lying down it fits
  CHECK(strip_nest_faults(p, nest_strip(p, quick())).empty());
}

TEST_CASE("nest: small parts go into a part's hole, clear of its contour by the spacing",
          "[nest][holes]") {
  // A 10 x 10 frame with a 6 x 6 hole and nine 2 x 2 squares: exactly the hole's fill.
  StripProblem p;
  p.width = 10.0;
  StripItem frame = item(0, rectangle(10, 10), 1);
  frame.shape.holes = {rectangle(6, 6, 2, 2)};
  p.items = {frame, item(1, rectangle(2, 2), 9, {0.0, 90.0})};
  const auto in_hole = [](const StripNest& nest) {
    int inside = 0;
    for (const Placement& c : nest.placements) {
      if (c.item != 1) continue;
      const Box2 box =
          bounding_box(placed(item(1, rectangle(2, 2), 1).shape, c.rotation_deg, c.offset).outer);
      inside += box.lo.x() >= 2 && box.hi.x() <= 8 && box.lo.y() >= 2 && box.hi.y() <= 8;
    }
    return inside;
  };
  StripNest nest = nest_strip(p, quick());
  INFO(lines(strip_nest_faults(p, nest)));
  CHECK(strip_nest_faults(p, nest).empty());
  CHECK(in_hole(nest) == 9);
  CHECK(nest.length == Approx(10.0).margin(1e-5));
  // With a spacing of 0.5 two rows of two fit: 0.5 + 2 + 0.5 + 2 + 0.5 <= 6.
  StripNestOptions spaced = quick(0.5, 0.5);
  nest = nest_strip(p, spaced);
  CHECK(strip_nest_faults(p, nest, 0.5).empty());
  CHECK(in_hole(nest) == 4);
  // Without parts in holes every square lies beside the frame.
  StripNestOptions outside = quick();
  outside.in_holes = false;
  nest = nest_strip(p, outside);
  CHECK(strip_nest_faults(p, nest).empty());
  CHECK(in_hole(nest) == 0);
  CHECK(nest.length > 10.0);
}

TEST_CASE("nest: on a sheet the hole is used before a second sheet is opened",
          "[nest][sheets][holes]") {
  SheetProblem p;
  StripItem frame = item(0, rectangle(10, 10), 2);
  frame.shape.holes = {rectangle(6, 6, 2, 2)};
  p.items = {frame, item(1, rectangle(3, 3), 8)};
  p.stock = {{10.0, 10.0}};
  const SheetNest nest = nest_sheets(p, quick());
  CHECK(sheet_nest_faults(p, nest).empty());
  CHECK(nest.sheets.size() == 2);  // four squares in each frame's hole
  CHECK(nest.unplaced.empty());
}

TEST_CASE("nest: squares fill whole sheets, a new sheet only when one is full", "[nest][sheets]") {
  SheetProblem p;
  p.items = {item(0, rectangle(1, 1), 5)};
  p.stock = {{2.0, 2.0}};
  StripNestOptions o = quick();
  StripProgress last;
  o.progress = [&](const StripProgress& progress) { last = progress; };
  const SheetNest nest = nest_sheets(p, o);
  CHECK(sheet_nest_faults(p, nest).empty());
  REQUIRE(nest.sheets.size() == 2);
  CHECK(last.sheets == 2);
  CHECK(last.density == Approx(5.0 / 8.0));
  CHECK(nest.utilisation[0] == Approx(1.0));
  CHECK(nest.utilisation[1] == Approx(0.25));
  CHECK(nest.unplaced.empty());
}

TEST_CASE("nest: the margin is kept along every edge of the sheet", "[nest][sheets]") {
  SheetProblem p;
  p.items = {item(0, rectangle(1, 1), 4)};
  p.stock = {{2.25, 2.25}};
  p.margin = 0.125;  // 2.25 - 2 x 0.125 = 2: four squares exactly
  SheetNest nest = nest_sheets(p, quick());
  CHECK(sheet_nest_faults(p, nest).empty());
  CHECK(nest.sheets.size() == 1);
  p.margin = 0.25;  // 1.75 left: one square a sheet
  nest = nest_sheets(p, quick());
  CHECK(sheet_nest_faults(p, nest).empty());
  CHECK(nest.sheets.size() == 4);
  // A placement moved into the margin is a fault.
  nest.placements[0].offset = {0.2, 0.3};
  CHECK(sheet_nest_faults(p, nest).size() == 1);
}

TEST_CASE("nest: a part larger than every sheet is listed and the rest nested", "[nest][sheets]") {
  SheetProblem p;
  p.items = {item(0, rectangle(1, 1), 3), item(1, rectangle(5, 1), 1, {0.0, 90.0})};
  p.stock = {{3.0, 2.0}, {4.0, 4.0}};
  const SheetNest nest = nest_sheets(p, quick());
  CHECK(sheet_nest_faults(p, nest).empty());
  CHECK(nest.unplaced == std::vector<int>{1});
  CHECK(nest.placements.size() == 3);
  REQUIRE(nest.sheets.size() == 1);
  CHECK(nest.sheets[0] == 0);  // the first size the first copy fits
}

TEST_CASE("nest: a big part opens the size it fits, and small ones join it", "[nest][sheets]") {
  SheetProblem p;
  p.items = {item(0, rectangle(3, 3), 1), item(1, rectangle(1, 1), 2)};
  p.stock = {{1.0, 1.0}, {10.0, 10.0}};
  const SheetNest nest = nest_sheets(p, quick());
  CHECK(sheet_nest_faults(p, nest).empty());
  CHECK(nest.sheets == std::vector<int>{1});
}

TEST_CASE("nest: real parts on sheets with margin and spacing stay exact", "[nest][sheets]") {
  const auto dir = test::nesting_data_dir();
  if (!dir) return;
  const StripProblem strip = read_strip_instance(*dir / "shirts.json");
  SheetProblem p;
  p.items = strip.items;
  p.stock = {{30.0, 20.0}};
  p.margin = 0.5;
  const StripNestOptions o = quick(1.0, 0.25);
  const SheetNest nest = nest_sheets(p, o);
  const std::vector<std::string> faults = sheet_nest_faults(p, nest, o.spacing);
  INFO(lines(faults));
  CHECK(faults.empty());
  CHECK(static_cast<int>(nest.placements.size()) == strip.copies());
  // The sheets hold the parts' area, no sheet holds more than its own.
  double held = 0.0;
  for (double u : nest.utilisation) {
    CHECK(u <= 1.0);
    held += u * 30.0 * 20.0;
  }
  CHECK(held == Approx(strip.item_area()));
}

TEST_CASE("nest: stock, margins and spacing out of range are refused", "[nest][sheets]") {
  SheetProblem p;
  p.items = {item(0, rectangle(1, 1), 1)};
  CHECK(error_of([&] { nest_sheets(p, quick()); }).code() == ErrorCode::bad_option);  // no stock
  p.stock = {{0.0, 2.0}};
  CHECK(error_of([&] { nest_sheets(p, quick()); }).code() == ErrorCode::bad_option);
  p.stock = {{2.0, 2.0}};
  p.margin = 1.0;
  CHECK(error_of([&] { nest_sheets(p, quick()); }).code() == ErrorCode::bad_option);
  p.margin = -0.1;
  CHECK(error_of([&] { nest_sheets(p, quick()); }).code() == ErrorCode::bad_option);
  p.margin = 0.0;
  StripNestOptions o = quick();
  o.spacing = 2.0;
  CHECK(error_of([&] { nest_sheets(p, o); }).code() == ErrorCode::bad_option);
}
