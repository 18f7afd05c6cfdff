#include "sheet_work.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include "core/geometry.hpp"
#include "core/union_find.hpp"

namespace blankflat::sheet_detail {

namespace {

bool has_directed(const std::array<int, 3>& t, int a, int b) {
  for (int k = 0; k < 3; ++k)
    if (t[k] == a && t[(k + 1) % 3] == b) return true;
  return false;
}

int corner_of(const std::array<int, 3>& t, int v) {
  for (int k = 0; k < 3; ++k)
    if (t[k] == v) return k;
  return -1;
}

// Spatial hash of integer cells.
struct CellHash {
  size_t operator()(const std::array<long long, 3>& c) const {
    return static_cast<size_t>(c[0] * 73856093LL ^ c[1] * 19349663LL ^ c[2] * 83492791LL);
  }
};
using Grid = std::unordered_map<std::array<long long, 3>, std::vector<int>, CellHash>;

std::array<long long, 3> cell_of(const Eigen::Vector3d& p, double size) {
  return {static_cast<long long>(std::floor(p.x() / size)),
          static_cast<long long>(std::floor(p.y() / size)),
          static_cast<long long>(std::floor(p.z() / size))};
}

std::vector<EdgeKey> boundary_edges(const EdgeFaces& ef) {
  std::vector<EdgeKey> out;
  for (const auto& [k, fs] : ef)
    if (fs.size() == 1) out.push_back(k);
  std::sort(out.begin(), out.end());  // deterministic order
  return out;
}

// Merges boundary vertices closer than `tol`; returns how many were merged away.
// The vertices of `edges`, each once, in increasing order.
std::vector<int> edge_vertices(const std::vector<EdgeKey>& edges) {
  std::vector<int> vertices;
  vertices.reserve(2 * edges.size());
  for (EdgeKey k : edges) {
    vertices.push_back(key_lo(k));
    vertices.push_back(key_hi(k));
  }
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  return vertices;
}

int merge_close_vertices(SheetWork& w, double tol) {
  const auto ef = edge_faces(w);
  const auto bedges = boundary_edges(ef);
  const int nv = w.vertex_count();
  std::vector<double> shortest(static_cast<size_t>(nv), std::numeric_limits<double>::infinity());
  for (const auto& [k, fs] : ef) {
    const double l = (w.V[key_lo(k)] - w.V[key_hi(k)]).norm();
    shortest[key_lo(k)] = std::min(shortest[key_lo(k)], l);
    shortest[key_hi(k)] = std::min(shortest[key_hi(k)], l);
  }
  const std::vector<int> bverts = edge_vertices(bedges);

  Grid grid;
  for (int v : bverts) grid[cell_of(w.V[v], tol)].push_back(v);
  UnionFind uf(nv);
  int merged = 0;
  for (int v : bverts) {
    const auto c = cell_of(w.V[v], tol);
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (int u : it->second) {
            if (u <= v) continue;
            const double d = (w.V[u] - w.V[v]).norm();
            // The half-edge-length guard keeps two ends of one real edge apart.
            if (d < tol && d < 0.5 * std::min(shortest[u], shortest[v]) &&
                uf.find(u) != uf.find(v)) {
              uf.unite(u, v);
              ++merged;
            }
          }
        }
  }
  if (merged == 0) return 0;
  for (auto& t : w.F)
    for (int& v : t) v = uf.find(v);
  std::unordered_map<EdgeKey, int> tags;
  for (const auto& [k, c] : w.edge_curve) {
    const int a = uf.find(key_lo(k));
    const int b = uf.find(key_hi(k));
    if (a != b) tags.emplace(edge_key(a, b), c);
  }
  w.edge_curve = std::move(tags);
  return merged;
}

// Stitches boundary vertices lying within `tol` of another boundary edge into that edge (one
// edge per triangle per round). Returns how many vertices were stitched.
int stitch_t_junctions(SheetWork& w, double tol) {
  int stitched = 0;
  for (int round = 0; round < 64; ++round) {
    const auto ef = edge_faces(w);
    const auto bedges = boundary_edges(ef);
    if (bedges.empty()) break;
    double mean = 0.0;
    for (EdgeKey k : bedges) mean += (w.V[key_lo(k)] - w.V[key_hi(k)]).norm();
    const double cell = std::max(tol, mean / static_cast<double>(bedges.size()));
    Grid grid;
    for (size_t i = 0; i < bedges.size(); ++i) {
      const Eigen::Vector3d& p = w.V[key_lo(bedges[i])];
      const Eigen::Vector3d& q = w.V[key_hi(bedges[i])];
      const auto lo = cell_of(p.cwiseMin(q) - Eigen::Vector3d::Constant(tol), cell);
      const auto hi = cell_of(p.cwiseMax(q) + Eigen::Vector3d::Constant(tol), cell);
      for (long long x = lo[0]; x <= hi[0]; ++x)
        for (long long y = lo[1]; y <= hi[1]; ++y)
          for (long long z = lo[2]; z <= hi[2]; ++z) grid[{x, y, z}].push_back(static_cast<int>(i));
    }
    const std::vector<int> bverts = edge_vertices(bedges);

    // edge index -> (t, vertex) of vertices to insert
    std::unordered_map<int, std::vector<std::pair<double, int>>> inserts;
    for (int v : bverts) {
      const auto it = grid.find(cell_of(w.V[v], cell));
      if (it == grid.end()) continue;
      for (int i : it->second) {
        const int a = key_lo(bedges[i]);
        const int b = key_hi(bedges[i]);
        if (a == v || b == v) continue;
        const int f = ef.at(bedges[i]).front();
        if (corner_of(w.F[f], v) >= 0) continue;
        const Eigen::Vector3d ab = w.V[b] - w.V[a];
        const double len2 = ab.squaredNorm();
        if (len2 == 0.0) continue;
        const double t = (w.V[v] - w.V[a]).dot(ab) / len2;
        if (t <= 1e-6 || t >= 1.0 - 1e-6) continue;
        if ((w.V[a] + t * ab - w.V[v]).norm() >= tol) continue;
        inserts[i].push_back({t, v});
      }
    }
    if (inserts.empty()) break;

    std::vector<char> face_done(w.F.size(), 0);
    std::vector<int> order;
    for (const auto& [i, list] : inserts) order.push_back(i);
    std::sort(order.begin(), order.end());
    for (int i : order) {
      auto list = inserts[i];
      const int f = ef.at(bedges[i]).front();
      if (face_done[f]) continue;
      face_done[f] = 1;
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end(),
                             [](const auto& x, const auto& y) { return x.second == y.second; }),
                 list.end());
      // Orient the edge the way triangle f runs it, then fan the chain from the third corner.
      int a = key_lo(bedges[i]);
      int b = key_hi(bedges[i]);
      if (!has_directed(w.F[f], a, b)) {
        std::swap(a, b);
        for (auto& [t, v] : list) t = 1.0 - t;
        std::reverse(list.begin(), list.end());
      }
      const int c = w.F[f][(corner_of(w.F[f], b) + 1) % 3];
      std::vector<int> chain{a};
      for (const auto& [t, v] : list) chain.push_back(v);
      chain.push_back(b);
      const int tag = w.face_tag[f];
      const auto curve = w.edge_curve.find(bedges[i]);
      for (size_t j = 0; j + 1 < chain.size(); ++j) {
        const std::array<int, 3> t{chain[j], chain[j + 1], c};
        if (j == 0) {
          w.F[f] = t;
        } else {
          w.F.push_back(t);
          w.face_tag.push_back(tag);
        }
        if (curve != w.edge_curve.end())
          w.edge_curve[edge_key(chain[j], chain[j + 1])] = curve->second;
      }
      if (curve != w.edge_curve.end()) w.edge_curve.erase(curve);
      stitched += static_cast<int>(list.size());
    }
  }
  return stitched;
}

}  // namespace

SheetWork SheetWork::from_mesh(const TriMesh& mesh) {
  SheetWork w;
  w.V.resize(static_cast<size_t>(mesh.vertex_count()));
  w.source.resize(w.V.size());
  for (int i = 0; i < mesh.vertex_count(); ++i) {
    w.V[i] = mesh.V.row(i).transpose();
    w.source[i] = i;
  }
  w.F.resize(static_cast<size_t>(mesh.triangle_count()));
  w.face_tag.assign(w.F.size(), kNoFaceTag);
  const bool tagged = mesh.face_tags.size() == mesh.triangle_count();
  for (int f = 0; f < mesh.triangle_count(); ++f) {
    w.F[f] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    if (tagged) w.face_tag[f] = mesh.face_tags[f];
  }
  w.curves = mesh.curves;
  w.charts = mesh.charts;
  for (const EdgeTag& e : mesh.edge_tags) w.edge_curve[edge_key(e.a, e.b)] = e.curve;
  return w;
}

TriMesh SheetWork::to_mesh() const {
  TriMesh m;
  m.V.resize(vertex_count(), 3);
  for (int i = 0; i < vertex_count(); ++i) m.V.row(i) = V[i].transpose();
  m.F.resize(face_count(), 3);
  m.face_tags.resize(face_count());
  std::set<EdgeKey> emitted;
  for (int f = 0; f < face_count(); ++f) {
    for (int k = 0; k < 3; ++k) {
      m.F(f, k) = F[f][k];
      const int a = F[f][k];
      const int b = F[f][(k + 1) % 3];
      const EdgeKey key = edge_key(a, b);
      const auto it = edge_curve.find(key);
      if (it != edge_curve.end() && emitted.insert(key).second)
        m.edge_tags.push_back({a, b, it->second});
    }
    m.face_tags[f] = face_tag[f];
  }
  m.curves = curves;
  m.charts = charts;
  return m;
}

int SheetWork::add_vertex(const Eigen::Vector3d& p, int src) {
  V.push_back(p);
  source.push_back(src);
  return vertex_count() - 1;
}

SheetWork SheetWork::subset(const std::vector<char>& keep) const {
  SheetWork out;
  out.curves = curves;
  out.charts = charts;
  std::vector<int> map(V.size(), -1);
  for (int f = 0; f < face_count(); ++f)
    if (keep[f])
      for (int v : F[f]) map[v] = 0;
  for (int v = 0; v < vertex_count(); ++v)
    if (map[v] == 0) map[v] = out.add_vertex(V[v], source[v]);
  for (int f = 0; f < face_count(); ++f) {
    if (!keep[f]) continue;
    out.F.push_back({map[F[f][0]], map[F[f][1]], map[F[f][2]]});
    out.face_tag.push_back(face_tag[f]);
  }
  for (const auto& [k, c] : edge_curve) {
    const int a = map[key_lo(k)];
    const int b = map[key_hi(k)];
    if (a >= 0 && b >= 0) out.edge_curve.emplace(edge_key(a, b), c);
  }
  return out;
}

EdgeFaces edge_faces(const SheetWork& w) {
  EdgeFaces ef;
  ef.reserve(w.F.size() * 2);
  for (int f = 0; f < w.face_count(); ++f)
    for (int k = 0; k < 3; ++k) ef[edge_key(w.F[f][k], w.F[f][(k + 1) % 3])].add(f);
  return ef;
}

std::vector<char> boundary_vertices(const SheetWork& w) {
  std::vector<char> on(w.V.size(), 0);
  for (const auto& [k, fs] : edge_faces(w))
    if (fs.size() == 1) on[key_lo(k)] = on[key_hi(k)] = 1;
  return on;
}

std::vector<double> angle_sums(const SheetWork& w) {
  std::vector<double> sum(w.V.size(), 0.0);
  for (const auto& t : w.F)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e1 = w.V[t[(k + 1) % 3]] - w.V[t[k]];
      const Eigen::Vector3d e2 = w.V[t[(k + 2) % 3]] - w.V[t[k]];
      sum[t[k]] += std::atan2(e1.cross(e2).norm(), e1.dot(e2));
    }
  return sum;
}

bool is_degenerate(const SheetWork& w, const std::array<int, 3>& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) return true;
  const Eigen::Vector3d &a = w.V[t[0]], &b = w.V[t[1]], &c = w.V[t[2]];
  const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
  return is_thin((b - a).cross(c - a).norm(), longest, kDroppedSliver);
}

int drop_degenerate(SheetWork& w) {
  std::set<std::array<int, 3>> seen;
  size_t out = 0;
  for (size_t f = 0; f < w.F.size(); ++f) {
    std::array<int, 3> sorted = w.F[f];
    std::sort(sorted.begin(), sorted.end());
    if (is_degenerate(w, w.F[f]) || !seen.insert(sorted).second) continue;
    w.F[out] = w.F[f];
    w.face_tag[out] = w.face_tag[f];
    ++out;
  }
  const int dropped = static_cast<int>(w.F.size() - out);
  w.F.resize(out);
  w.face_tag.resize(out);
  return dropped;
}

int split_vertices(SheetWork& w, const EdgeSet& cut) {
  const int nf = w.face_count();
  UnionFind corners(3 * nf);
  for (const auto& [k, fs] : edge_faces(w)) {
    if (fs.size() != 2 || cut.count(k) != 0) continue;
    const int a = key_lo(k);
    const int b = key_hi(k);
    const auto &t1 = w.F[fs[0]], &t2 = w.F[fs[1]];
    if (has_directed(t1, a, b) == has_directed(t2, a, b)) continue;  // inconsistent orientation
    corners.unite(3 * fs[0] + corner_of(t1, a), 3 * fs[1] + corner_of(t2, a));
    corners.unite(3 * fs[0] + corner_of(t1, b), 3 * fs[1] + corner_of(t2, b));
  }
  const auto old_faces = w.F;
  std::vector<int> keeper(w.V.size(), -1);  // corner class that keeps the vertex's index
  std::unordered_map<int, int> copy_of_class;
  int added = 0;
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = old_faces[f][k];
      const int r = corners.find(3 * f + k);
      if (keeper[v] < 0) keeper[v] = r;
      if (keeper[v] == r) continue;
      auto it = copy_of_class.find(r);
      if (it == copy_of_class.end()) {
        it = copy_of_class.emplace(r, w.add_vertex(w.V[v], w.source[v])).first;
        ++added;
      }
      w.F[f][k] = it->second;
    }
  if (added == 0) return 0;
  std::unordered_map<EdgeKey, int> tags;
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const auto it = w.edge_curve.find(edge_key(old_faces[f][k], old_faces[f][(k + 1) % 3]));
      if (it != w.edge_curve.end()) tags[edge_key(w.F[f][k], w.F[f][(k + 1) % 3])] = it->second;
    }
  w.edge_curve = std::move(tags);
  return added;
}

int stitch_gaps(SheetWork& w, double tolerance) {
  if (!(tolerance > 0.0) || w.F.empty()) return 0;
  int count = merge_close_vertices(w, tolerance);
  drop_degenerate(w);
  count += stitch_t_junctions(w, tolerance);
  drop_degenerate(w);
  return count;
}

}  // namespace blankflat::sheet_detail
