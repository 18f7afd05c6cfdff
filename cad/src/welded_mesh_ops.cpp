#include "welded_mesh_ops.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <vector>

#include "core/edge_key.hpp"
#include "core/rest_shape.hpp"

namespace blankflat::cad_detail {

namespace {
using Key = std::pair<int, int>;  // a directed edge

}  // namespace

int open_creases(TriMesh& mesh, const std::vector<CreaseStrip>& creases, double thickness) {
  int opened = 0;
  for (const CreaseStrip& crease : creases) {
    const Eigen::Index nf = mesh.F.rows();
    const auto tag = [&mesh](Eigen::Index t) { return mesh.face_tags(t); };
    std::map<Key, Eigen::Index> runs;  // directed edge -> the triangle that runs it
    for (Eigen::Index t = 0; t < nf; ++t) {
      for (int j = 0; j < 3; ++j) runs[{mesh.F(t, j), mesh.F(t, (j + 1) % 3)}] = t;
    }
    std::vector<Key> edges;  // as face_a's triangles run them
    for (const auto& [edge, t] : runs) {
      const auto other = runs.find({edge.second, edge.first});
      if (tag(t) == crease.face_a && other != runs.end() && tag(other->second) == crease.face_b)
        edges.push_back(edge);
    }
    if (edges.empty()) continue;
    ++opened;
    std::vector<int> on_crease;
    for (const auto& [a, b] : edges) on_crease.insert(on_crease.end(), {a, b});
    std::sort(on_crease.begin(), on_crease.end());
    on_crease.erase(std::unique(on_crease.begin(), on_crease.end()), on_crease.end());
    const Eigen::Vector3d o = mesh.V.row(on_crease.front());
    int far = on_crease.front();
    for (const int v : on_crease) {
      if ((mesh.V.row(v).transpose() - o).squaredNorm() >
          (mesh.V.row(far).transpose() - o).squaredNorm())
        far = v;
    }
    const Eigen::Vector3d d = (mesh.V.row(far).transpose() - o).normalized();
    // Directions from the crease into each face, and the lowest triangle standing on it.
    const auto across = [&](Eigen::Index t, const Key& edge) {
      int third = 0;
      for (int j = 0; j < 3; ++j) {
        if (mesh.F(t, j) != edge.first && mesh.F(t, j) != edge.second) third = mesh.F(t, j);
      }
      const Eigen::Vector3d w = mesh.V.row(third).transpose() - o;
      return Eigen::Vector3d(w - w.dot(d) * d);
    };
    Eigen::Vector3d u1 = Eigen::Vector3d::Zero(), u2 = Eigen::Vector3d::Zero();
    double lowest = std::numeric_limits<double>::infinity();
    for (const Key& edge : edges) {
      const Eigen::Vector3d w1 = across(runs[edge], edge),
                            w2 = across(runs[{edge.second, edge.first}], edge);
      u1 += w1.normalized();
      u2 += w2.normalized();
      lowest = std::min({lowest, w1.norm(), w2.norm()});
    }
    u1.normalize();
    u2.normalize();
    const double delta = std::min(0.05 * thickness, 0.25 * lowest);

    // Triangles on face_b's side of the crease take the copies; so do their boundary edges.
    std::vector<int> copy(static_cast<size_t>(mesh.V.rows()), -1);
    int count = static_cast<int>(mesh.V.rows());
    for (const int v : on_crease) copy[v] = count++;
    std::vector<char> on_b(static_cast<size_t>(nf), 0);
    for (Eigen::Index t = 0; t < nf; ++t) {
      bool touches = false;
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (int j = 0; j < 3; ++j) {
        touches = touches || copy[mesh.F(t, j)] >= 0;
        centre += mesh.V.row(mesh.F(t, j)).transpose() / 3.0;
      }
      if (!touches) continue;
      on_b[t] =
          tag(t) == crease.face_b || (tag(t) != crease.face_a && (centre - o).dot(u2 - u1) > 0.0);
    }
    for (EdgeTag& edge : mesh.edge_tags) {
      if (copy[edge.a] < 0 && copy[edge.b] < 0) continue;
      // A boundary edge is run by one triangle; an inner one (the crease's own CAD edge) by
      // two, and its tag goes with the triangle found first.
      auto t = runs.find({edge.a, edge.b});
      if (t == runs.end()) t = runs.find({edge.b, edge.a});
      if (t == runs.end() || !on_b[t->second]) continue;
      if (copy[edge.a] >= 0) edge.a = copy[edge.a];
      if (copy[edge.b] >= 0) edge.b = copy[edge.b];
    }
    for (Eigen::Index t = 0; t < nf; ++t) {
      for (int j = 0; j < 3 && on_b[t]; ++j) {
        if (copy[mesh.F(t, j)] >= 0) mesh.F(t, j) = copy[mesh.F(t, j)];
      }
    }
    mesh.V.conservativeResize(count, 3);
    for (const int v : on_crease) {
      mesh.V.row(copy[v]) = mesh.V.row(v) + delta * u2.transpose();
      mesh.V.row(v) += delta * u1.transpose();
    }
    // The strip, run against face_a's triangles along the crease.
    mesh.F.conservativeResize(nf + 2 * static_cast<Eigen::Index>(edges.size()), 3);
    mesh.face_tags.conservativeResize(mesh.F.rows());
    Eigen::Index row = nf;
    for (const auto& [a, b] : edges) {
      mesh.F.row(row++) << b, a, copy[a];
      mesh.F.row(row++) << b, copy[a], copy[b];
    }
    mesh.face_tags.tail(mesh.F.rows() - nf).setConstant(crease.strip_face);
    FaceChart strip;
    strip.face = crease.strip_face;
    strip.kind = FaceChart::Kind::stretch;
    strip.direction = (u2 - u1).normalized();
    strip.factor = (crease.width + 2.0 * delta) / (delta * (u2 - u1).norm());
    mesh.charts.push_back(strip);
  }
  return opened;
}

bool rests_flat(const TriMesh& mesh) {
  const Eigen::Index n = mesh.F.rows();
  if (n == 0) return true;
  // Rounding leaves some 1e-12 of the size; a misfit that matters to a blank is far above.
  const double tolerance =
      1e-7 * (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).norm();
  // Each triangle's rest shape in its own plane, counter-clockwise.
  std::vector<std::array<Eigen::Vector2d, 3>> shape(static_cast<size_t>(n));
  const std::vector<LocalTriangle> rest = rest_triangles(mesh);
  for (Eigen::Index t = 0; t < n; ++t) {
    const LocalTriangle& r = rest[static_cast<size_t>(t)];
    if (!(r.a > 0.0)) return false;
    shape[static_cast<size_t>(t)] = {Eigen::Vector2d::Zero(), Eigen::Vector2d(r.a, 0.0),
                                     Eigen::Vector2d(r.b, r.c)};
  }
  std::map<EdgeKey, std::vector<int>> triangles_on;
  for (Eigen::Index t = 0; t < n; ++t) {
    for (int j = 0; j < 3; ++j)
      triangles_on[edge_key(mesh.F(t, j), mesh.F(t, (j + 1) % 3))].push_back(static_cast<int>(t));
  }
  // Lays the triangles into the plane one from the next across their edges, as a paper model
  // is unfolded: a vertex placed twice at two places (a corner that closes, a ring of faces
  // round a hole that does not meet up) means the rest shapes do not fit flat.
  std::vector<Eigen::Vector2d> at(static_cast<size_t>(mesh.V.rows()));
  std::vector<char> placed(at.size(), 0), laid(static_cast<size_t>(n), 0);
  const auto lay = [&](int t, int from) {
    const auto& q = shape[static_cast<size_t>(t)];
    Eigen::Matrix2d rotation = Eigen::Matrix2d::Identity();
    Eigen::Vector2d origin = Eigen::Vector2d::Zero();
    if (from >= 0) {
      const int a = mesh.F(t, from), b = mesh.F(t, (from + 1) % 3);
      const Eigen::Vector2d want = at[static_cast<size_t>(b)] - at[static_cast<size_t>(a)];
      const Eigen::Vector2d have = q[(from + 1) % 3] - q[from];
      const double turn = std::atan2(want.y(), want.x()) - std::atan2(have.y(), have.x());
      rotation << std::cos(turn), -std::sin(turn), std::sin(turn), std::cos(turn);
      origin = at[static_cast<size_t>(a)] - rotation * q[from];
    }
    laid[static_cast<size_t>(t)] = 1;
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<size_t>(mesh.F(t, k));
      const Eigen::Vector2d p = origin + rotation * q[k];
      if (!placed[v]) {
        at[v] = p;
        placed[v] = 1;
      } else if ((at[v] - p).norm() > tolerance) {
        return false;
      }
    }
    return true;
  };
  for (Eigen::Index seed = 0; seed < n; ++seed) {
    if (laid[static_cast<size_t>(seed)]) continue;
    std::vector<int> next{static_cast<int>(seed)};
    // A seed of a new component starts from its own corners: none of them is placed yet,
    // unless two components share a vertex, and then they need not fit each other.
    for (int k = 0; k < 3; ++k) placed[static_cast<size_t>(mesh.F(seed, k))] = 0;
    if (!lay(static_cast<int>(seed), -1)) return false;
    while (!next.empty()) {
      const int t = next.back();
      next.pop_back();
      for (int j = 0; j < 3; ++j) {
        for (const int u : triangles_on[edge_key(mesh.F(t, j), mesh.F(t, (j + 1) % 3))]) {
          if (laid[static_cast<size_t>(u)]) continue;
          int from = 0;  // the edge in u's own order: it runs b -> a there
          while (mesh.F(u, from) != mesh.F(t, (j + 1) % 3)) ++from;
          if (mesh.F(u, (from + 1) % 3) != mesh.F(t, j)) return false;  // turned over
          if (!lay(u, from)) return false;
          next.push_back(u);
        }
      }
    }
  }
  return true;
}

bool boundaries_touch(const TriMesh& mesh, double tolerance) {
  std::map<EdgeKey, int> uses;
  for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
    for (int j = 0; j < 3; ++j) ++uses[edge_key(mesh.F(t, j), mesh.F(t, (j + 1) % 3))];
  }
  std::vector<EdgeKey> edges;
  double mean = 0.0;
  for (const auto& [edge, count] : uses) {
    if (count != 1) continue;
    edges.push_back(edge);
    mean += (mesh.V.row(key_lo(edge)) - mesh.V.row(key_hi(edge))).norm();
  }
  if (edges.empty()) return false;
  // Edges binned in cubes of about their mean length, each vertex looked up in its own cube.
  const double cell = std::max(tolerance, mean / static_cast<double>(edges.size()));
  using Cell = std::array<long long, 3>;
  const auto cell_of = [cell](const Eigen::Vector3d& p) {
    return Cell{static_cast<long long>(std::floor(p.x() / cell)),
                static_cast<long long>(std::floor(p.y() / cell)),
                static_cast<long long>(std::floor(p.z() / cell))};
  };
  std::map<Cell, std::vector<size_t>> grid;
  std::set<int> ends;
  for (size_t i = 0; i < edges.size(); ++i) {
    const Eigen::Vector3d p = mesh.V.row(key_lo(edges[i])), q = mesh.V.row(key_hi(edges[i]));
    const Cell lo = cell_of(p.cwiseMin(q).array() - tolerance);
    const Cell hi = cell_of(p.cwiseMax(q).array() + tolerance);
    for (long long x = lo[0]; x <= hi[0]; ++x)
      for (long long y = lo[1]; y <= hi[1]; ++y)
        for (long long z = lo[2]; z <= hi[2]; ++z) grid[{x, y, z}].push_back(i);
    ends.insert(key_lo(edges[i]));
    ends.insert(key_hi(edges[i]));
  }
  for (const int v : ends) {
    const Eigen::Vector3d p = mesh.V.row(v);
    const auto it = grid.find(cell_of(p));
    if (it == grid.end()) continue;
    for (const size_t i : it->second) {
      const int a = key_lo(edges[i]), b = key_hi(edges[i]);
      if (a == v || b == v) continue;
      const Eigen::Vector3d pa = mesh.V.row(a), ab = Eigen::Vector3d(mesh.V.row(b)) - pa;
      const double along = std::clamp((p - pa).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      if ((pa + along * ab - p).norm() <= tolerance) return true;
    }
  }
  return false;
}

int strongly_curved_vertices(const TriMesh& mesh) {
  std::map<EdgeKey, int> uses;
  std::vector<double> angles(static_cast<size_t>(mesh.V.rows()), 0.0);
  for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
    for (int j = 0; j < 3; ++j) {
      const int a = mesh.F(t, j), b = mesh.F(t, (j + 1) % 3), c = mesh.F(t, (j + 2) % 3);
      ++uses[edge_key(a, b)];
      const Eigen::Vector3d u = mesh.V.row(b) - mesh.V.row(a), v = mesh.V.row(c) - mesh.V.row(a);
      angles[a] += std::atan2(u.cross(v).norm(), u.dot(v));
    }
  }
  std::vector<char> boundary(angles.size(), 0);
  for (const auto& [edge, count] : uses) {
    if (count != 2) boundary[key_lo(edge)] = boundary[key_hi(edge)] = 1;
  }
  // A formed feature's faces curve both ways: their angles fall short of 360 degrees by their
  // curvature, which is no fold.
  std::set<int> formed;
  for (const FaceChart& chart : mesh.charts)
    if (chart.stiffness < 1.0) formed.insert(chart.face);
  std::vector<char> on_formed(angles.size(), 0);
  if (!formed.empty() && mesh.face_tags.size() == mesh.F.rows()) {
    for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
      if (!formed.count(mesh.face_tags(t))) continue;
      for (int j = 0; j < 3; ++j) on_formed[static_cast<size_t>(mesh.F(t, j))] = 1;
    }
  }
  int count = 0;
  for (size_t v = 0; v < angles.size(); ++v) {
    if (!boundary[v] && !on_formed[v] && angles[v] > 0.0 && std::abs(angles[v] - 2.0 * M_PI) > 0.5)
      ++count;
  }
  return count;
}

}  // namespace blankflat::cad_detail
