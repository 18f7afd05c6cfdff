#pragma once
// EdgeKey: an undirected mesh edge {a, b} as one integer, the key of every edge table.

#include <algorithm>
#include <cstdint>

namespace blankflat {

/// The undirected edge {a, b} (vertex indices >= 0, either order): the lower index in the high
/// 32 bits, so keys sort by their lower vertex first.
using EdgeKey = std::uint64_t;

inline EdgeKey edge_key(int a, int b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b));
  const auto hi = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}
/// The lower vertex of an edge.
inline int key_lo(EdgeKey k) { return static_cast<int>(k >> 32); }
/// The higher vertex of an edge.
inline int key_hi(EdgeKey k) { return static_cast<int>(k & 0xffffffffu); }

}  // namespace blankflat
