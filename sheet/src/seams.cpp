#include "seams.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

#include "core/error.hpp"

namespace blankflat::sheet_detail {

namespace {

enum Label : char { kInterior = 0, kFrom = 1, kTo = 2, kOther = 3 };

std::vector<char> label_vertices(const SheetWork& w, const std::vector<int>& from,
                                 const std::vector<int>& to) {
  std::vector<char> lab = boundary_vertices(w);
  for (char& l : lab) l = l ? kOther : kInterior;
  for (int v : from) lab[v] = kFrom;
  for (int v : to) lab[v] = kTo;
  return lab;
}

// Shortest path over interior edges accepted by `usable`, from any source to the first vertex
// labelled kTo, through interior vertices only. Empty when there is none.
std::vector<int> shortest_path(const SheetWork& w, const EdgeFaces& ef,
                               const std::vector<char>& lab, const std::vector<int>& sources,
                               const std::function<bool(EdgeKey, const EdgeUse&)>& usable) {
  const int nv = w.vertex_count();
  std::vector<std::vector<int>> adj(static_cast<size_t>(nv));
  for (const auto& [k, fs] : ef) {
    if (fs.size() != 2 || !usable(k, fs)) continue;
    adj[key_lo(k)].push_back(key_hi(k));
    adj[key_hi(k)].push_back(key_lo(k));
  }
  std::vector<double> dist(static_cast<size_t>(nv), std::numeric_limits<double>::infinity());
  std::vector<int> prev(static_cast<size_t>(nv), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (int s : sources) {
    dist[s] = 0.0;
    queue.push({0.0, s});
  }
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > dist[u]) continue;
    if (lab[u] == kTo) {
      std::vector<int> path{u};
      while (prev[path.back()] >= 0) path.push_back(prev[path.back()]);
      std::reverse(path.begin(), path.end());
      return path;
    }
    if (lab[u] != kInterior && d > 0.0) continue;
    for (int x : adj[u]) {
      if (lab[x] == kFrom || lab[x] == kOther) continue;
      const double nd = d + (w.V[x] - w.V[u]).norm();
      if (nd < dist[x]) {
        dist[x] = nd;
        prev[x] = u;
        queue.push({nd, x});
      }
    }
  }
  return {};
}

Eigen::Vector3d closest_on_loop(const SheetWork& w, const std::vector<int>& loop,
                                const Eigen::Vector3d& p, double* distance) {
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d at = w.V[loop.front()];
  for (size_t i = 0; i < loop.size(); ++i) {
    const Eigen::Vector3d& a = w.V[loop[i]];
    const Eigen::Vector3d ab = w.V[loop[(i + 1) % loop.size()]] - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector3d q = a + t * ab;
    const double d = (q - p).norm();
    if (d < best) {
      best = d;
      at = q;
    }
  }
  if (distance) *distance = best;
  return at;
}

// Splits the sheet along its section by the plane through vertex `a` with normal `m`, in the
// strip of triangles the section crosses from `a` (`scale`: the seam's length); returns the section
// as a vertex path from a to the `to` loop, or empty. `w` and `lab` are modified even on failure
// (callers pass copies).
std::vector<int> plane_section(SheetWork& w, std::vector<char>& lab, int a,
                               const Eigen::Vector3d& m, double scale) {
  const int nv = w.vertex_count();
  std::vector<double> d(static_cast<size_t>(nv));
  for (int v = 0; v < nv; ++v) d[v] = m.dot(w.V[v] - w.V[a]);
  // Vertices on the plane up to rounding are on it (a grid column along a generator).
  for (double& x : d)
    if (std::abs(x) <= 1e-10 * scale) x = 0.0;
  d[a] = 0.0;

  EdgeFaces ef = edge_faces(w);
  auto meets = [&](int u, int v) {
    return std::min(d[u], d[v]) <= 0.0 && std::max(d[u], d[v]) >= 0.0;
  };
  // The strip: triangles reached from a's fan through edges that meet the plane.
  std::vector<char> in_strip(w.F.size(), 0);
  std::vector<int> stack;
  for (int f = 0; f < w.face_count(); ++f)
    if (w.F[f][0] == a || w.F[f][1] == a || w.F[f][2] == a) {
      in_strip[f] = 1;
      stack.push_back(f);
    }
  std::vector<int> strip;
  while (!stack.empty()) {
    const int f = stack.back();
    stack.pop_back();
    strip.push_back(f);
    for (int k = 0; k < 3; ++k) {
      const int u = w.F[f][k];
      const int v = w.F[f][(k + 1) % 3];
      if (!meets(u, v)) continue;
      for (int g : ef.at(edge_key(u, v)))
        if (!in_strip[g]) {
          in_strip[g] = 1;
          stack.push_back(g);
        }
    }
  }
  std::sort(strip.begin(), strip.end());

  // A crossing within 2 % of an edge's end is taken at that end (the vertex counts as on the
  // plane) rather than leaving a sliver triangle; the seam then bends by under 2 % of an edge.
  constexpr double kSnap = 0.02;
  for (int f : strip)
    for (int k = 0; k < 3; ++k) {
      const int u = w.F[f][k];
      const int v = w.F[f][(k + 1) % 3];
      if (!(d[u] * d[v] < 0.0)) continue;
      const double t = d[u] / (d[u] - d[v]);
      if (t < kSnap)
        d[u] = 0.0;
      else if (t > 1.0 - kSnap)
        d[v] = 0.0;
    }
  std::unordered_map<EdgeKey, int> mid;
  for (int f : strip)
    for (int k = 0; k < 3; ++k) {
      const int u = w.F[f][k];
      const int v = w.F[f][(k + 1) % 3];
      const EdgeKey key = edge_key(u, v);
      if (!(d[u] * d[v] < 0.0) || mid.count(key)) continue;
      const double t = d[u] / (d[u] - d[v]);
      const int x = w.add_vertex((1.0 - t) * w.V[u] + t * w.V[v]);
      d.push_back(0.0);
      const bool border = ef.at(key).size() == 1;
      lab.push_back(border && lab[u] == lab[v] ? lab[u] : static_cast<char>(kInterior));
      mid.emplace(key, x);
      const auto tag = w.edge_curve.find(key);
      if (tag != w.edge_curve.end()) {
        const int c = tag->second;
        w.edge_curve.erase(tag);
        w.edge_curve[edge_key(u, x)] = c;
        w.edge_curve[edge_key(x, v)] = c;
      }
    }
  for (int f : strip) {
    const auto t = w.F[f];
    int m01[3];
    int count = 0;
    for (int k = 0; k < 3; ++k) {
      const auto it = mid.find(edge_key(t[k], t[(k + 1) % 3]));
      m01[k] = it == mid.end() ? -1 : it->second;
      count += m01[k] >= 0;
    }
    if (count == 0) continue;
    const int tag = w.face_tag[f];
    auto emit = [&](bool first, std::array<int, 3> tri) {
      if (first) {
        w.F[f] = tri;
      } else {
        w.F.push_back(tri);
        w.face_tag.push_back(tag);
      }
    };
    if (count == 1) {
      const int k = m01[0] >= 0 ? 0 : (m01[1] >= 0 ? 1 : 2);
      emit(true, {t[k], m01[k], t[(k + 2) % 3]});
      emit(false, {m01[k], t[(k + 1) % 3], t[(k + 2) % 3]});
      continue;
    }
    // Two split edges: c0 is the corner between them, alone on its side of the plane.
    const int k = m01[0] < 0 ? 2 : (m01[1] < 0 ? 0 : 1);
    const int c0 = t[k], c1 = t[(k + 1) % 3], c2 = t[(k + 2) % 3];
    const int a01 = m01[k], a20 = m01[(k + 2) % 3];
    emit(true, {c0, a01, a20});
    if ((w.V[a01] - w.V[c2]).squaredNorm() < (w.V[c1] - w.V[a20]).squaredNorm()) {
      emit(false, {a01, c1, c2});
      emit(false, {a01, c2, a20});
    } else {
      emit(false, {a01, c1, a20});
      emit(false, {c1, c2, a20});
    }
  }
  ef = edge_faces(w);
  return shortest_path(w, ef, lab, {a}, [&](EdgeKey k, const EdgeUse&) {
    return d[key_lo(k)] == 0.0 && d[key_hi(k)] == 0.0;
  });
}

Eigen::Vector3d vertex_normal(const SheetWork& w, int v) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (const auto& t : w.F)
    if (t[0] == v || t[1] == v || t[2] == v)
      n += (w.V[t[1]] - w.V[t[0]]).cross(w.V[t[2]] - w.V[t[0]]);
  return n;
}

std::vector<int> straight_seam(SheetWork& w, const std::vector<int>& from,
                               const std::vector<int>& to) {
  // Start candidates: the vertices of `from` closest to `to` first, spread along the loop so
  // that a hole in the way of one start does not block the next ones too.
  std::vector<std::pair<double, int>> order;
  for (size_t i = 0; i < from.size(); ++i) {
    double dist = 0.0;
    closest_on_loop(w, to, w.V[from[i]], &dist);
    order.push_back({dist, static_cast<int>(i)});
  }
  std::sort(order.begin(), order.end());
  const int n = static_cast<int>(from.size());
  const int spacing = std::max(1, n / 16);
  std::vector<int> tried;
  for (const auto& entry : order) {
    const int i = entry.second;  // a named copy: clang 14 cannot capture structured bindings
    if (tried.size() >= 8) break;
    const bool near = std::any_of(tried.begin(), tried.end(), [&](int j) {
      const int gap = std::abs(i - j);
      return std::min(gap, n - gap) < spacing;
    });
    if (near) continue;
    tried.push_back(i);
    const int a = from[i];
    const Eigen::Vector3d target = closest_on_loop(w, to, w.V[a], nullptr);
    const Eigen::Vector3d m = (target - w.V[a]).cross(vertex_normal(w, a));
    if (!(m.norm() > 0.0)) continue;
    SheetWork trial = w;
    std::vector<char> lab = label_vertices(trial, from, to);
    auto path = plane_section(trial, lab, a, m.normalized(), (target - w.V[a]).norm());
    if (!path.empty()) {
      w = std::move(trial);
      return path;
    }
  }
  return {};
}

}  // namespace

SeamSource cut_seam(SheetWork& w, const std::vector<int>& from, const std::vector<int>& to,
                    std::vector<int>* path_out) {
  std::vector<int> path;
  SeamSource kind = SeamSource::cad_edges;
  {
    const auto ef = edge_faces(w);
    const auto lab = label_vertices(w, from, to);
    path = shortest_path(w, ef, lab, from, [&](EdgeKey k, const EdgeUse& fs) {
      const int t0 = w.face_tag[fs[0]], t1 = w.face_tag[fs[1]];
      return w.edge_curve.count(k) != 0 || (t0 != t1 && t0 != kFillerTag && t1 != kFillerTag);
    });
  }
  if (path.empty()) {
    kind = SeamSource::straight;
    path = straight_seam(w, from, to);
  }
  if (path.empty()) {
    kind = SeamSource::shortest_edges;
    const auto ef = edge_faces(w);
    path = shortest_path(w, ef, label_vertices(w, from, to), from,
                         [](EdgeKey, const EdgeUse&) { return true; });
  }
  if (path.size() < 2)
    throw Error(
        fmt::format("a sheet closed around an axis cannot be cut open: every path between its two "
                    "end loops crosses another boundary; give the CAD edges to cut along with "
                    "--cut-edges ('blankflat info' lists the edges by index)"),
        ErrorCode::closed_surface);
  EdgeSet cut;
  for (size_t i = 0; i + 1 < path.size(); ++i) cut.insert(edge_key(path[i], path[i + 1]));
  split_vertices(w, cut);
  if (path_out) *path_out = path;
  return kind;
}

}  // namespace blankflat::sheet_detail
