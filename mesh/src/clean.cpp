#include "mesh/clean.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace blankflat {

namespace {

using Cell = std::array<std::int64_t, 3>;

// Open-addressing map from grid cell to the first kept vertex in it; the others in the same
// cell are chained through `next`.
class CellMap {
 public:
  explicit CellMap(int expected)
      : mask_(std::bit_ceil(static_cast<size_t>(std::max(expected, 1)) * 2) - 1),
        keys_(mask_ + 1),
        heads_(mask_ + 1, -1) {}

  int find(const Cell& c) const {
    for (size_t i = hash(c) & mask_;; i = (i + 1) & mask_) {
      if (heads_[i] < 0) return -1;
      if (keys_[i] == c) return heads_[i];
    }
  }

  // The head slot of cell c, created empty (-1) when new.
  int& head(const Cell& c) {
    for (size_t i = hash(c) & mask_;; i = (i + 1) & mask_) {
      if (heads_[i] < 0) {
        keys_[i] = c;
        return heads_[i];
      }
      if (keys_[i] == c) return heads_[i];
    }
  }

 private:
  static size_t hash(const Cell& c) {
    // splitmix64 finaliser over a combination of the three cell numbers.
    std::uint64_t h = static_cast<std::uint64_t>(c[0]) * 0x9E3779B97F4A7C15ull ^
                      static_cast<std::uint64_t>(c[1]) * 0xC2B2AE3D27D4EB4Full ^
                      static_cast<std::uint64_t>(c[2]) * 0x165667B19E3779F9ull;
    h ^= h >> 31;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 29;
    return static_cast<size_t>(h);
  }

  size_t mask_;
  std::vector<Cell> keys_;
  std::vector<int> heads_;  // -1: the slot is free (a used slot always has a vertex)
};

// Per input vertex the index of the input vertex it merges into (itself when kept).
std::vector<int> weld(const TriMesh& mesh, double tol) {
  const int nv = mesh.vertex_count();
  std::vector<int> rep(static_cast<size_t>(nv));
  std::vector<int> next(static_cast<size_t>(nv), -1);
  CellMap cells(nv);
  const double limit = 9.0e18;  // cell numbers must fit an int64
  // Cells are 2 tol wide: a point within tol of x lies, along each axis, in x's cell or in
  // the neighbour on the side of the nearer cell wall, so 8 cells cover the search.
  const double width = 2.0 * tol;
  const double tol2 = tol * tol;
  for (int v = 0; v < nv; ++v) {
    if (!all_finite(mesh.V.row(v))) {
      throw Error("vertex " + std::to_string(v) + " has a non-finite coordinate",
                  ErrorCode::bad_mesh);
    }
    Cell c, side{0, 0, 0};
    for (int d = 0; d < 3; ++d) {
      const double x = mesh.V(v, d) + 0.0;  // + 0.0 turns -0 into +0
      if (tol == 0.0) {
        std::memcpy(&c[d], &x, sizeof x);  // exact welding: the bits are the cell
        continue;
      }
      const double q = std::floor(x / width);
      if (!(std::abs(q) < limit)) {
        throw Error("the weld tolerance " + std::to_string(tol) +
                        " mm is too small for coordinates this large; raise it",
                    ErrorCode::bad_option);
      }
      c[d] = static_cast<std::int64_t>(q);
      side[d] = x / width - q < 0.5 ? -1 : 1;
    }
    int found = -1;
    for (int corner = 0; corner < (tol == 0.0 ? 1 : 8); ++corner) {
      const Cell n{c[0] + ((corner & 1) ? side[0] : 0), c[1] + ((corner & 2) ? side[1] : 0),
                   c[2] + ((corner & 4) ? side[2] : 0)};
      for (int u = cells.find(n); u >= 0; u = next[u]) {
        if ((found < 0 || u < found) && (mesh.V.row(u) - mesh.V.row(v)).squaredNorm() <= tol2) {
          found = u;
        }
      }
    }
    if (found >= 0) {
      rep[v] = found;
      continue;
    }
    rep[v] = v;
    int& head = cells.head(c);
    next[v] = head;
    head = v;
  }
  return rep;
}

double min_height(const TriMesh& m, int a, int b, int c) {
  const Eigen::Vector3d pa = m.V.row(a), pb = m.V.row(b), pc = m.V.row(c);
  const double longest = std::sqrt(
      std::max({(pb - pa).squaredNorm(), (pc - pb).squaredNorm(), (pa - pc).squaredNorm()}));
  if (longest == 0.0) return 0.0;
  return (pb - pa).cross(pc - pa).norm() / longest;
}

}  // namespace

CleanResult clean_mesh(const TriMesh& mesh, const CleanOptions& options) {
  const int nv = mesh.vertex_count();
  const int nf = mesh.triangle_count();
  if (!(options.weld_tolerance >= 0.0) || !std::isfinite(options.weld_tolerance)) {
    throw Error("the weld tolerance must be a finite number >= 0 mm, not " +
                    std::to_string(options.weld_tolerance),
                ErrorCode::bad_option);
  }
  if (nf > 0 && (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= nv)) {
    throw std::out_of_range("clean_mesh: a triangle refers to a vertex outside V");
  }
  CleanResult result;
  CleanReport& report = result.report;
  const std::vector<int> rep = weld(mesh, options.weld_tolerance);

  // Triangles that survive, in input order, with welded corners.
  std::vector<int> kept;
  kept.reserve(static_cast<size_t>(nf));
  std::vector<std::array<int, 3>> corners;
  corners.reserve(static_cast<size_t>(nf));
  for (int t = 0; t < nf; ++t) {
    const int a = rep[mesh.F(t, 0)], b = rep[mesh.F(t, 1)], c = rep[mesh.F(t, 2)];
    if (a == b || b == c || c == a) {
      ++report.repeated_index_triangles;
      continue;
    }
    if (options.degenerate_height >= 0.0 &&
        min_height(mesh, a, b, c) <= options.degenerate_height) {
      ++report.zero_area_triangles;
      continue;
    }
    kept.push_back(t);
    corners.push_back({a, b, c});
  }
  if (options.remove_duplicates) {
    std::vector<std::array<int, 3>> sorted(corners);
    for (auto& s : sorted) std::sort(s.begin(), s.end());
    std::vector<int> order(corners.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](int i, int j) { return sorted[i] != sorted[j] ? sorted[i] < sorted[j] : i < j; });
    std::vector<char> drop(corners.size(), 0);
    for (size_t i = 1; i < order.size(); ++i) {
      if (sorted[order[i]] == sorted[order[i - 1]]) drop[order[i]] = 1;
    }
    size_t w = 0;
    for (size_t i = 0; i < corners.size(); ++i) {
      if (drop[i]) continue;
      kept[w] = kept[i];
      corners[w] = corners[i];
      ++w;
    }
    report.duplicate_triangles = static_cast<int>(corners.size() - w);
    kept.resize(w);
    corners.resize(w);
  }

  // Number the kept vertices in input order.
  std::vector<char> keep(static_cast<size_t>(nv), 0);
  for (int v = 0; v < nv; ++v) {
    if (rep[v] == v) {
      keep[v] = options.remove_unreferenced ? 0 : 1;
    } else {
      ++report.welded_vertices;
    }
  }
  for (const auto& c : corners) keep[c[0]] = keep[c[1]] = keep[c[2]] = 1;
  std::vector<int> number(static_cast<size_t>(nv), -1);
  int count = 0;
  for (int v = 0; v < nv; ++v) {
    if (keep[v]) number[v] = count++;
  }
  report.unreferenced_vertices = nv - report.welded_vertices - count;

  TriMesh& out = result.mesh;
  out.V.resize(count, 3);
  for (int v = 0; v < nv; ++v) {
    if (number[v] >= 0) out.V.row(number[v]) = mesh.V.row(v);
  }
  const int nk = static_cast<int>(kept.size());
  out.F.resize(nk, 3);
  out.face_tags.resize(nk);
  result.triangle_source.resize(nk);
  const bool tagged = mesh.face_tags.size() == nf;
  for (int t = 0; t < nk; ++t) {
    for (int k = 0; k < 3; ++k) out.F(t, k) = number[corners[t][k]];
    out.face_tags[t] = tagged ? mesh.face_tags[kept[t]] : kNoFaceTag;
    result.triangle_source[t] = kept[t];
  }
  result.vertex_map.resize(nv);
  for (int v = 0; v < nv; ++v) result.vertex_map[v] = number[rep[v]];

  out.curves = mesh.curves;
  out.charts = mesh.charts;
  for (const EdgeTag& e : mesh.edge_tags) {
    const bool valid = e.a >= 0 && e.a < nv && e.b >= 0 && e.b < nv;
    const int a = valid ? result.vertex_map[e.a] : -1, b = valid ? result.vertex_map[e.b] : -1;
    if (a < 0 || b < 0 || a == b) {
      ++report.dropped_edge_tags;
      continue;
    }
    out.edge_tags.push_back({a, b, e.curve});
  }
  return result;
}

int remove_unused_vertices(TriMesh& mesh) {
  std::vector<int> new_index(static_cast<size_t>(mesh.V.rows()), -1);
  int count = 0;
  for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
    for (int j = 0; j < 3; ++j) {
      int& slot = new_index[mesh.F(t, j)];
      if (slot < 0) slot = count++;
      mesh.F(t, j) = slot;
    }
  }
  Eigen::Matrix<double, Eigen::Dynamic, 3> V(count, 3);
  for (size_t i = 0; i < new_index.size(); ++i) {
    if (new_index[i] >= 0) V.row(new_index[i]) = mesh.V.row(static_cast<Eigen::Index>(i));
  }
  const int removed = static_cast<int>(mesh.V.rows()) - count;
  mesh.V = V;
  std::vector<EdgeTag> tags;
  for (EdgeTag tag : mesh.edge_tags) {
    if (new_index[tag.a] < 0 || new_index[tag.b] < 0) continue;
    tag.a = new_index[tag.a];
    tag.b = new_index[tag.b];
    tags.push_back(tag);
  }
  mesh.edge_tags = tags;
  return removed;
}

}  // namespace blankflat
