#pragma once
// UnionFind: disjoint sets over 0..n-1 (connected pieces, welded vertices, smooth regions).

#include <algorithm>
#include <numeric>
#include <vector>

namespace blankflat {

/// Disjoint sets with path halving. The smaller index becomes the root of a union, so each set
/// is named by its lowest member: a welded vertex keeps the lowest index, and the order of the
/// roots is the order of the sets' first members.
class UnionFind {
 public:
  explicit UnionFind(int n) : parent_(static_cast<size_t>(n)) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }

  /// The root of x's set.
  int find(int x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }

  /// Joins the sets of a and b; true when they were apart.
  bool unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    parent_[std::max(a, b)] = std::min(a, b);
    return true;
  }

 private:
  std::vector<int> parent_;
};

}  // namespace blankflat
