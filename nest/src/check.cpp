#include "nest/check.hpp"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/geometry.hpp"

namespace blankflat {

namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using Polygon = CGAL::Polygon_2<Kernel>;
using PolygonWithHoles = CGAL::Polygon_with_holes_2<Kernel>;

Polygon exact(const Ring& ring, bool counter_clockwise) {
  Polygon p;
  for (const Eigen::Vector2d& q : ring) p.push_back(Kernel::Point_2(q.x(), q.y()));
  if (p.is_counterclockwise_oriented() != counter_clockwise) p.reverse_orientation();
  return p;
}

PolygonWithHoles exact(const Shape& shape) {
  PolygonWithHoles p(exact(shape.outer, true));
  for (const Ring& hole : shape.holes) p.add_hole(exact(hole, false));
  return p;
}

// The least distance between two rings (each one's points against the other's segments: for
// segments that do not cross, the least distance is at an end of one).
double ring_distance(const Ring& a, const Ring& b) {
  double least = INFINITY;
  for (int pass = 0; pass < 2; ++pass) {
    const Ring& u = pass ? b : a;
    const Ring& v = pass ? a : b;
    for (const Eigen::Vector2d& p : u)
      for (size_t k = 0; k < v.size(); ++k)
        least = std::min(least, distance_to_segment(p, v[k], v[(k + 1) % v.size()]));
  }
  return least;
}

// The least distance between the two shapes' contours, holes included (a part in a hole).
double boundary_distance(const Shape& a, const Shape& b) {
  double least = ring_distance(a.outer, b.outer);
  for (const Ring& hole : a.holes) least = std::min(least, ring_distance(hole, b.outer));
  for (const Ring& hole : b.holes) least = std::min(least, ring_distance(a.outer, hole));
  return least;
}

// One placed copy as the checks see it.
struct Placed {
  std::string name;  // "copy 3 (item 7)"
  int item = -1;     // -1 when the placement names no item
  double rotation_deg = 0.0;
  Shape shape;
  Box2 box;
};

// The placed copies of `items`, and the faults of their items and rotations.
template <class PlacementT>
std::vector<Placed> place_all(const std::vector<StripItem>& items,
                              const std::vector<PlacementT>& placements,
                              std::vector<std::string>& faults) {
  std::vector<Placed> out;
  for (size_t k = 0; k < placements.size(); ++k) {
    const PlacementT& p = placements[k];
    Placed c;
    c.rotation_deg = p.rotation_deg;
    if (p.item < 0 || p.item >= static_cast<int>(items.size())) {
      faults.push_back("placement " + std::to_string(k) + " names no item");
      out.push_back(c);
      continue;
    }
    const StripItem& item = items[static_cast<size_t>(p.item)];
    c.item = p.item;
    c.name = "copy " + std::to_string(k) + " (item " + std::to_string(item.id) + ")";
    if (std::find(item.rotations_deg.begin(), item.rotations_deg.end(), p.rotation_deg) ==
        item.rotations_deg.end())
      faults.push_back(c.name + " is turned by " + std::to_string(p.rotation_deg) +
                       " degrees, which the item does not allow");
    c.shape = placed(item.shape, p.rotation_deg, p.offset);
    c.box = bounding_box(c.shape.outer);
    out.push_back(std::move(c));
  }
  return out;
}

// Faults of two copies among `group` overlapping or nearer than `spacing`.
void overlap_faults(const std::vector<const Placed*>& group, double spacing,
                    std::vector<std::string>& faults) {
  std::vector<PolygonWithHoles> polygons;
  for (const Placed* c : group)
    polygons.push_back(c->item >= 0 ? exact(c->shape) : PolygonWithHoles());
  for (size_t a = 0; a < group.size(); ++a)
    for (size_t b = a + 1; b < group.size(); ++b) {
      if (group[a]->item < 0 || group[b]->item < 0) continue;
      // Boxes apart by more than the spacing: the parts are too (exact for 0: the boxes' sides
      // are the parts' own coordinates).
      const Box2 &u = group[a]->box, &v = group[b]->box;
      if (u.hi.x() + spacing <= v.lo.x() || v.hi.x() + spacing <= u.lo.x() ||
          u.hi.y() + spacing <= v.lo.y() || v.hi.y() + spacing <= u.lo.y())
        continue;
      const std::string pair = group[a]->name + " and " + group[b]->name;
      if (CGAL::do_intersect(polygons[a], polygons[b])) {
        faults.push_back(pair + " overlap");
      } else if (spacing > 0 && boundary_distance(group[a]->shape, group[b]->shape) < spacing) {
        faults.push_back(pair + " are nearer than the spacing");
      }
    }
}

// Faults of items placed (and left out) other than their demand times.
void count_faults(const std::vector<StripItem>& items, const std::vector<int>& count,
                  std::vector<std::string>& faults) {
  for (size_t i = 0; i < items.size(); ++i)
    if (count[i] != items[i].demand)
      faults.push_back("item " + std::to_string(items[i].id) + " is placed " +
                       std::to_string(count[i]) + " times, not " + std::to_string(items[i].demand));
}

}  // namespace

std::vector<std::string> strip_nest_faults(const StripProblem& problem, const StripNest& nest,
                                           double spacing) {
  std::vector<std::string> faults;
  const std::vector<Placed> copies = place_all(problem.items, nest.placements, faults);
  std::vector<int> count(problem.items.size(), 0);
  std::vector<const Placed*> group;
  for (const Placed& c : copies) {
    if (c.item < 0) continue;
    ++count[static_cast<size_t>(c.item)];
    group.push_back(&c);
    if (c.box.lo.x() < 0 || c.box.hi.x() > nest.length || c.box.lo.y() < 0 ||
        c.box.hi.y() > problem.width)
      faults.push_back(c.name + " lies outside the strip");
  }
  count_faults(problem.items, count, faults);
  overlap_faults(group, spacing, faults);
  return faults;
}

std::vector<std::string> sheet_nest_faults(const SheetProblem& problem, const SheetNest& nest,
                                           double spacing) {
  std::vector<std::string> faults;
  const std::vector<Placed> copies = place_all(problem.items, nest.placements, faults);
  std::vector<int> count(problem.items.size(), 0);
  for (int item : nest.unplaced)
    if (item >= 0 && item < static_cast<int>(count.size())) ++count[static_cast<size_t>(item)];
  std::vector<std::vector<const Placed*>> on(nest.sheets.size());
  for (size_t k = 0; k < copies.size(); ++k) {
    const Placed& c = copies[k];
    if (c.item < 0) continue;
    ++count[static_cast<size_t>(c.item)];
    const int sheet = nest.placements[k].sheet;
    if (sheet < 0 || sheet >= static_cast<int>(nest.sheets.size()) || nest.sheets[sheet] < 0 ||
        nest.sheets[sheet] >= static_cast<int>(problem.stock.size())) {
      faults.push_back(c.name + " is on no sheet of a size at hand");
      continue;
    }
    on[static_cast<size_t>(sheet)].push_back(&c);
    const StockSheet& size = problem.stock[static_cast<size_t>(nest.sheets[sheet])];
    const double m = problem.margin;
    if (c.box.lo.x() < m || c.box.hi.x() > size.length - m || c.box.lo.y() < m ||
        c.box.hi.y() > size.width - m)
      faults.push_back(c.name + " lies outside sheet " + std::to_string(sheet) + "'s margins");
  }
  count_faults(problem.items, count, faults);
  for (const auto& group : on) overlap_faults(group, spacing, faults);
  return faults;
}

}  // namespace blankflat
