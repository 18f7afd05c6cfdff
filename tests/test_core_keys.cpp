// core/: UnionFind (unions, finds, each set named by its lowest member, component counts of
// chains and stars, a partition checked against a flood fill of the same graph) and EdgeKey
// (symmetric, its documented bit layout and sort order, key_lo and key_hi, distinct keys for
// distinct pairs, vertex indices up to INT_MAX).

#include <algorithm>
#include <catch2/catch.hpp>
#include <climits>
#include <cstdint>
#include <set>
#include <utility>
#include <vector>

#include "core/edge_key.hpp"
#include "core/union_find.hpp"

using namespace blankflat;

namespace {

int component_count(UnionFind& uf, int n) {
  int roots = 0;
  for (int i = 0; i < n; ++i) roots += uf.find(i) == i;
  return roots;
}

/// The lowest vertex of each vertex's connected component, by a flood fill of the edges.
std::vector<int> lowest_in_component(int n, const std::vector<std::pair<int, int>>& edges) {
  std::vector<std::vector<int>> adjacent(n);
  for (const auto& [a, b] : edges) {
    adjacent[a].push_back(b);
    adjacent[b].push_back(a);
  }
  std::vector<int> label(n, -1);
  for (int seed = 0; seed < n; ++seed) {  // ascending: each component's first seed is its lowest
    if (label[seed] >= 0) continue;
    std::vector<int> stack = {seed};
    label[seed] = seed;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (const int u : adjacent[v])
        if (label[u] < 0) {
          label[u] = seed;
          stack.push_back(u);
        }
    }
  }
  return label;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// UnionFind

TEST_CASE("core: UnionFind starts with every element a set of its own", "[core][union_find]") {
  UnionFind uf(8);
  for (int i = 0; i < 8; ++i) CHECK(uf.find(i) == i);
  CHECK(component_count(uf, 8) == 8);
}

TEST_CASE("core: UnionFind unite joins sets transitively and tells whether they were apart",
          "[core][union_find]") {
  UnionFind uf(6);
  CHECK(uf.unite(1, 4));
  CHECK(uf.unite(4, 5));
  // 1 ~ 4 and 4 ~ 5 give 1 ~ 5 without a union of their own.
  CHECK(uf.find(1) == uf.find(5));
  CHECK_FALSE(uf.unite(5, 1));
  CHECK_FALSE(uf.unite(1, 5));
  CHECK_FALSE(uf.unite(4, 4));
  CHECK_FALSE(uf.unite(0, 0));
  // Elements never united stay apart.
  CHECK(uf.find(0) != uf.find(1));
  CHECK(uf.find(2) != uf.find(3));
  CHECK(uf.find(2) != uf.find(5));
  CHECK(uf.unite(2, 3));
  CHECK(uf.find(2) == uf.find(3));
  CHECK(uf.find(3) != uf.find(4));
  // Joining the two sets through other members joins all of them.
  CHECK(uf.unite(3, 5));
  for (const int v : {1, 2, 3, 4, 5}) CHECK(uf.find(v) == uf.find(1));
  CHECK(uf.find(0) == 0);
  CHECK(component_count(uf, 6) == 2);
}

TEST_CASE("core: UnionFind find is idempotent and names each set by its lowest member",
          "[core][union_find]") {
  UnionFind uf(12);
  // Unions from the high end down and in mixed argument order.
  CHECK(uf.unite(11, 9));
  CHECK(uf.unite(9, 10));
  CHECK(uf.unite(7, 11));
  CHECK(uf.unite(10, 3));
  CHECK(uf.unite(8, 6));
  CHECK(uf.unite(2, 8));
  const std::vector<int> want = {0, 1, 2, 3, 4, 5, 2, 3, 2, 3, 3, 3};
  for (int i = 0; i < 12; ++i) {
    INFO("element " << i);
    const int root = uf.find(i);
    CHECK(root == want[i]);
    CHECK(uf.find(root) == root);
    CHECK(uf.find(i) == root);  // a second find, after the first one's path halving
  }
  // The order of the roots is the order of the sets' first members.
  std::vector<int> roots;
  for (int i = 0; i < 12; ++i)
    if (uf.find(i) == i) roots.push_back(i);
  CHECK(roots == std::vector<int>{0, 1, 2, 3, 4, 5});
}

TEST_CASE("core: UnionFind gives the component counts of a chain and a star",
          "[core][union_find]") {
  // 20 elements: a chain 0 - 1 - ... - 9, a star of centre 15 and leaves 12 13 14 16 17, and
  // 10 11 18 19 alone: six components.
  UnionFind uf(20);
  int joined = 0;
  for (int i = 0; i + 1 < 10; ++i) joined += uf.unite(i, i + 1);
  CHECK(component_count(uf, 20) == 20 - 9);
  for (const int leaf : {12, 13, 14, 16, 17}) joined += uf.unite(15, leaf);
  CHECK(joined == 9 + 5);
  CHECK(component_count(uf, 20) == 6);
  for (int i = 0; i < 10; ++i) CHECK(uf.find(i) == 0);
  for (const int v : {12, 13, 14, 15, 16, 17}) CHECK(uf.find(v) == 12);
  for (const int v : {10, 11, 18, 19}) CHECK(uf.find(v) == v);
  // Closing the chain into a ring and joining leaves of the star again join nothing.
  CHECK_FALSE(uf.unite(9, 0));
  CHECK_FALSE(uf.unite(13, 17));
  CHECK(component_count(uf, 20) == 6);
  // A bridge between the chain and the star: five.
  CHECK(uf.unite(16, 4));
  CHECK(component_count(uf, 20) == 5);
  CHECK(uf.find(15) == 0);
}

TEST_CASE("core: UnionFind joins a long chain united from its far end", "[core][union_find]") {
  // Each union hangs the set so far under a new lower root: a deep tree for the finds to halve.
  const int n = 200000;
  UnionFind uf(n);
  for (int i = n - 1; i > 0; --i) REQUIRE(uf.unite(i, i - 1));
  CHECK(uf.find(n - 1) == 0);
  CHECK(component_count(uf, n) == 1);
  CHECK_FALSE(uf.unite(0, n - 1));
}

TEST_CASE("core: UnionFind partitions a graph as a flood fill does", "[core][union_find]") {
  // 300 vertices and 220 pseudo-random edges (a fixed linear congruential sequence): many
  // components of many sizes.
  const int n = 300;
  std::vector<std::pair<int, int>> edges;
  std::uint32_t state = 12345;
  const auto next = [&state] {
    state = state * 1664525u + 1013904223u;
    return static_cast<int>((state >> 8) % n);
  };
  for (int k = 0; k < 220; ++k) {
    const int a = next();
    edges.emplace_back(a, next());
  }
  const std::vector<int> want = lowest_in_component(n, edges);
  REQUIRE(std::set<int>(want.begin(), want.end()).size() > 50);  // not one big component
  UnionFind uf(n);
  int joined = 0;
  for (const auto& [a, b] : edges) joined += uf.unite(a, b);
  const int components = static_cast<int>(std::set<int>(want.begin(), want.end()).size());
  CHECK(joined == n - components);
  CHECK(component_count(uf, n) == components);
  for (int v = 0; v < n; ++v) {
    INFO("vertex " << v);
    CHECK(uf.find(v) == want[v]);
  }
}

// ---------------------------------------------------------------------------------------------
// EdgeKey

TEST_CASE("core: edge_key is symmetric in its two vertices", "[core][edge_key]") {
  for (int a = 0; a < 40; ++a)
    for (int b = 0; b < 40; ++b) {
      INFO(a << " " << b);
      CHECK(edge_key(a, b) == edge_key(b, a));
    }
  CHECK(edge_key(INT_MAX, 0) == edge_key(0, INT_MAX));
  CHECK(edge_key(INT_MAX - 1, INT_MAX) == edge_key(INT_MAX, INT_MAX - 1));
  CHECK(edge_key(123456789, 987654321) == edge_key(987654321, 123456789));
}

TEST_CASE("core: edge_key puts the lower vertex in the high 32 bits", "[core][edge_key]") {
  CHECK(edge_key(1, 2) == ((std::uint64_t{1} << 32) | 2u));
  CHECK(edge_key(2, 1) == ((std::uint64_t{1} << 32) | 2u));
  CHECK(edge_key(0, 7) == 7u);
  CHECK(edge_key(0, 0) == 0u);
  CHECK(edge_key(5, 5) == ((std::uint64_t{5} << 32) | 5u));
  CHECK(edge_key(INT_MAX, 3) == ((std::uint64_t{3} << 32) | 0x7fffffffu));
}

TEST_CASE("core: key_lo and key_hi recover the ordered pair", "[core][edge_key]") {
  const std::vector<std::pair<int, int>> pairs = {{0, 1},
                                                  {1, 0},
                                                  {3, 3},
                                                  {0, 0},
                                                  {17, 4},
                                                  {65535, 65536},
                                                  {1 << 30, (1 << 30) + 1},
                                                  {0, INT_MAX},
                                                  {INT_MAX, 0},
                                                  {INT_MAX, INT_MAX - 1},
                                                  {INT_MAX - 1, INT_MAX},
                                                  {INT_MAX, INT_MAX},
                                                  {2000000000, 7}};
  for (const auto& [a, b] : pairs) {
    INFO(a << " " << b);
    const EdgeKey k = edge_key(a, b);
    CHECK(key_lo(k) == std::min(a, b));
    CHECK(key_hi(k) == std::max(a, b));
    CHECK(key_lo(k) <= key_hi(k));
    CHECK(edge_key(key_lo(k), key_hi(k)) == k);
  }
}

TEST_CASE("core: distinct vertex pairs give distinct edge keys", "[core][edge_key]") {
  // Every unordered pair over 0 .. 63 and over 64 indices just below INT_MAX, and the pairs
  // between the two ranges.
  std::vector<int> vertices;
  for (int v = 0; v < 64; ++v) vertices.push_back(v);
  for (int v = 0; v < 64; ++v) vertices.push_back(INT_MAX - v);
  std::set<EdgeKey> keys;
  std::set<std::pair<int, int>> pairs;
  for (size_t i = 0; i < vertices.size(); ++i)
    for (size_t j = i; j < vertices.size(); ++j) {
      const int a = vertices[i], b = vertices[j];
      pairs.emplace(std::min(a, b), std::max(a, b));
      keys.insert(edge_key(a, b));
    }
  CHECK(pairs.size() == 128 * 129 / 2);
  CHECK(keys.size() == pairs.size());
}

TEST_CASE("core: edge keys sort by their lower vertex first", "[core][edge_key]") {
  CHECK(edge_key(1, 100) < edge_key(2, 3));
  CHECK(edge_key(1, INT_MAX) < edge_key(2, 2));
  CHECK(edge_key(5, 6) < edge_key(5, 7));
  CHECK(edge_key(0, INT_MAX) < edge_key(1, 1));
  CHECK(edge_key(INT_MAX - 1, INT_MAX) < edge_key(INT_MAX, INT_MAX));
  // Sorting keys sorts their ordered pairs lexicographically.
  std::vector<std::pair<int, int>> pairs = {{9, 2}, {3, 8}, {3, 4}, {0, INT_MAX}, {INT_MAX, 7},
                                            {1, 1}, {7, 3}, {2, 9}, {4, 3}};
  std::vector<EdgeKey> keys;
  for (auto& [a, b] : pairs) {
    keys.push_back(edge_key(a, b));
    if (a > b) std::swap(a, b);
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  REQUIRE(keys.size() == pairs.size());
  for (size_t i = 0; i < keys.size(); ++i) {
    CHECK(key_lo(keys[i]) == pairs[i].first);
    CHECK(key_hi(keys[i]) == pairs[i].second);
  }
}
