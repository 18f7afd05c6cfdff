#include "export/cut_loops.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>

#include "core/trimesh.hpp"
#include "core/union_find.hpp"

namespace blankflat {

using Eigen::Vector2d;

namespace {

bool continuous(const Drawing& drawing, const DrawingEntity& e) {
  const LineStyle style = style_of(drawing, e);
  return style == LineStyle::continuous || style == LineStyle::by_layer;
}

// An open piece to chain: an entity, and the nodes its ends meet others at.
struct Piece {
  int entity;
  int from = -1, to = -1;  // nodes
};

// One step along a chain: a piece, walked backwards when reversed.
struct Step {
  int piece;
  bool reversed;
};

// Joins every two piece ends (piece p's start is end 2p, its end 2p + 1) that lie within
// `tolerance`; returns each end's node, numbered by first end.
std::vector<int> nodes_of_ends(const std::vector<Vector2d>& ends, double tolerance) {
  const int n = static_cast<int>(ends.size());
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return std::tie(ends[a].x(), ends[a].y(), a) < std::tie(ends[b].x(), ends[b].y(), b);
  });
  UnionFind sets(n);
  for (int k = 0; k < n; ++k) {
    const Vector2d& p = ends[order[k]];
    for (int j = k - 1; j >= 0 && p.x() - ends[order[j]].x() <= tolerance; --j) {
      if ((p - ends[order[j]]).norm() <= tolerance) sets.unite(order[k], order[j]);
    }
  }
  std::vector<int> node(static_cast<size_t>(n), -1), number(static_cast<size_t>(n), -1);
  int next = 0;
  for (int e = 0; e < n; ++e) {
    int& id = number[sets.find(e)];
    if (id < 0) id = next++;
    node[e] = id;
  }
  return node;
}

// `c` closed: its last point, which meets the first, left for the first, or for a single arc
// (nearly a whole turn) a straight segment added from its end to its start.
Contour closed_up(Contour c) {
  if (c.segment_count() >= 2) {
    c.points.pop_back();
  } else {
    c.bulges.push_back(0.0);
  }
  c.closed = true;
  return c;
}

// The closed contour along `steps`: each piece's points but its last, whose place the next
// piece's first point takes.
Contour chained(const Drawing& drawing, const std::vector<Piece>& pieces,
                const std::vector<Step>& steps) {
  if (steps.size() == 1) return closed_up(drawing.entities[pieces[steps[0].piece].entity].curve);
  Contour c;
  for (const Step& s : steps) {
    const Contour& piece = drawing.entities[pieces[s.piece].entity].curve;
    const int n = static_cast<int>(piece.points.size());
    for (int i = 0; i + 1 < n; ++i) {
      if (s.reversed) {
        c.points.push_back(piece.points[n - 1 - i]);
        c.bulges.push_back(-piece.bulges[n - 2 - i]);
      } else {
        c.points.push_back(piece.points[i]);
        c.bulges.push_back(piece.bulges[i]);
      }
    }
  }
  return c;
}

// A drawing's open pieces chained into loops.
class Chainer {
 public:
  Chainer(const Drawing& drawing, std::vector<Piece> pieces, double tolerance)
      : drawing_(drawing), pieces_(std::move(pieces)) {
    std::vector<Vector2d> ends;
    for (const Piece& p : pieces_) {
      const Contour& c = drawing.entities[p.entity].curve;
      ends.push_back(c.points.front());
      ends.push_back(c.points.back());
    }
    const std::vector<int> node = nodes_of_ends(ends, tolerance);
    for (size_t p = 0; p < pieces_.size(); ++p) {
      pieces_[p].from = node[2 * p];
      pieces_[p].to = node[2 * p + 1];
    }
    alive_.assign(pieces_.size(), true);
    drop_copies();
    at_node_.resize(ends.size());
    for (size_t p = 0; p < pieces_.size(); ++p) {
      if (!alive_[p]) continue;
      at_node_[pieces_[p].from].push_back(static_cast<int>(p));
      at_node_[pieces_[p].to].push_back(static_cast<int>(p));
    }
    drop_loose_ends();
  }

  void loops(std::vector<CutLoop>& out) {
    std::vector<bool> used(pieces_.size(), false);
    auto unused_at = [&](int node) {
      for (int q : at_node_[node]) {
        if (alive_[q] && !used[q]) return q;
      }
      return -1;
    };
    for (size_t first = 0; first < pieces_.size(); ++first) {
      if (!alive_[first] || used[first]) continue;
      // Walks on, and each time the chain comes back to a node it left, the steps since then
      // are a loop; a chain that reaches a node with no piece left is dropped.
      std::vector<Step> chain;
      std::map<int, size_t> step_from;  // node -> the chain's step that leaves it
      int node = pieces_[first].from;
      for (int next = static_cast<int>(first); next >= 0; next = unused_at(node)) {
        used[next] = true;
        const Piece& p = pieces_[next];
        const bool reversed = p.from != node;
        step_from[node] = chain.size();
        chain.push_back({next, reversed});
        node = reversed ? p.from : p.to;
        if (const auto back = step_from.find(node); back != step_from.end()) {
          const size_t k = back->second;
          emit({chain.begin() + static_cast<std::ptrdiff_t>(k), chain.end()}, out);
          for (size_t i = k; i < chain.size(); ++i) step_from.erase(start_of(chain[i]));
          chain.resize(k);
        }
      }
    }
  }

 private:
  int start_of(const Step& s) const {
    return s.reversed ? pieces_[s.piece].to : pieces_[s.piece].from;
  }

  // A second copy of a line or arc between the same two nodes would make a loop of the two
  // and break the loop the first belongs to.
  void drop_copies() {
    std::map<std::pair<int, int>, std::vector<double>> seen;  // bulges from the lower node
    for (size_t p = 0; p < pieces_.size(); ++p) {
      const Contour& c = drawing_.entities[pieces_[p].entity].curve;
      if (c.segment_count() != 1) continue;
      const bool forward = pieces_[p].from <= pieces_[p].to;
      const double bulge = forward ? c.bulges[0] : -c.bulges[0];
      std::vector<double>& bulges = seen[std::minmax(pieces_[p].from, pieces_[p].to)];
      if (std::any_of(bulges.begin(), bulges.end(),
                      [&](double b) { return std::abs(b - bulge) <= 1e-9; })) {
        alive_[p] = false;
      } else {
        bulges.push_back(bulge);
      }
    }
  }

  // Pieces with an end no other piece meets, until none is left.
  void drop_loose_ends() {
    std::vector<int> degree(at_node_.size(), 0), loose;
    for (size_t n = 0; n < at_node_.size(); ++n) {
      degree[n] = static_cast<int>(at_node_[n].size());
      if (degree[n] == 1) loose.push_back(static_cast<int>(n));
    }
    while (!loose.empty()) {
      const int n = loose.back();
      loose.pop_back();
      for (int p : at_node_[n]) {
        if (!alive_[p]) continue;
        alive_[p] = false;
        for (int end : {pieces_[p].from, pieces_[p].to}) {
          if (--degree[end] == 1) loose.push_back(end);
        }
      }
    }
  }

  void emit(std::vector<Step> steps, std::vector<CutLoop>& out) const {
    // Started at its first entity in the drawing, so that the loop's layer is that one's.
    const auto first =
        std::min_element(steps.begin(), steps.end(), [&](const Step& a, const Step& b) {
          return pieces_[a.piece].entity < pieces_[b.piece].entity;
        });
    std::rotate(steps.begin(), first, steps.end());
    CutLoop loop;
    loop.contour = chained(drawing_, pieces_, steps);
    for (const Step& s : steps) loop.entities.push_back(pieces_[s.piece].entity);
    out.push_back(std::move(loop));
  }

  const Drawing& drawing_;
  std::vector<Piece> pieces_;
  std::vector<bool> alive_;
  std::vector<std::vector<int>> at_node_;  // the alive pieces meeting at each node, in order
};

}  // namespace

std::vector<CutLoop> cut_loops(const Drawing& drawing, double tolerance) {
  const double tol = tolerance > 0.0 ? tolerance : 0.0;
  std::vector<CutLoop> loops;
  std::vector<Piece> open;
  for (size_t i = 0; i < drawing.entities.size(); ++i) {
    const DrawingEntity& e = drawing.entities[i];
    const Contour& c = e.curve;
    if (e.kind == DrawingEntity::Kind::text || c.points.size() < 2 || !continuous(drawing, e))
      continue;
    const bool well_formed =
        c.bulges.size() == c.points.size() - (c.closed ? 0 : 1) &&
        std::all_of(c.points.begin(), c.points.end(),
                    [](const Vector2d& p) { return all_finite(p); }) &&
        std::all_of(c.bulges.begin(), c.bulges.end(), [](double b) { return is_finite(b); });
    if (!well_formed) continue;
    if (c.closed || c.is_circle) {
      loops.push_back({c, 0, 0, {static_cast<int>(i)}});
    } else if ((c.points.back() - c.points.front()).norm() <= tol) {
      // Closes on itself (an open polyline back to its start, an arc of nearly a whole turn),
      // unless it is one straight segment of no length.
      if (c.segment_count() < 2 && c.bulges[0] == 0.0) continue;
      loops.push_back({closed_up(c), 0, 0, {static_cast<int>(i)}});
    } else {
      open.push_back({static_cast<int>(i)});
    }
  }
  Chainer(drawing, std::move(open), tol).loops(loops);
  std::stable_sort(loops.begin(), loops.end(), [](const CutLoop& a, const CutLoop& b) {
    return a.entities.front() < b.entities.front();
  });
  for (CutLoop& loop : loops) {
    const DrawingEntity& first = drawing.entities[loop.entities.front()];
    loop.layer = first.layer;
    loop.colour = first.colour;
  }
  return loops;
}

}  // namespace blankflat
