#include "cad/sheet_mesh_ops.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <map>
#include <vector>

namespace blankflat::cad_detail {

namespace {
using Key = std::pair<int, int>;
Key undirected(int a, int b) { return a < b ? Key{a, b} : Key{b, a}; }

double triangle_area(const TriMesh& m, Eigen::Index t) {
  const Eigen::Vector3d a = m.V.row(m.F(t, 0)), b = m.V.row(m.F(t, 1)), c = m.V.row(m.F(t, 2));
  return 0.5 * (b - a).cross(c - a).norm();
}
}  // namespace

int orient_consistently(TriMesh& mesh, bool* orientable) {
  const Eigen::Index nf = mesh.F.rows();
  std::map<Key, std::vector<Eigen::Index>> edge_triangles;
  for (Eigen::Index t = 0; t < nf; ++t) {
    for (int j = 0; j < 3; ++j) edge_triangles[undirected(mesh.F(t, j), mesh.F(t, (j + 1) % 3))].push_back(t);
  }
  // Does triangle t run from a to b?
  const auto runs = [&mesh](Eigen::Index t, int a, int b) {
    for (int j = 0; j < 3; ++j) {
      if (mesh.F(t, j) == a && mesh.F(t, (j + 1) % 3) == b) return true;
    }
    return false;
  };
  std::vector<int> flip(static_cast<size_t>(nf), -1);  // -1 unvisited, 0 keep, 1 flip
  bool ok = true;
  int flipped = 0;
  for (Eigen::Index seed = 0; seed < nf; ++seed) {
    if (flip[seed] >= 0) continue;
    std::vector<Eigen::Index> component{seed}, stack{seed};
    flip[seed] = 0;
    while (!stack.empty()) {
      const Eigen::Index t = stack.back();
      stack.pop_back();
      for (int j = 0; j < 3; ++j) {
        int a = mesh.F(t, j), b = mesh.F(t, (j + 1) % 3);
        if (flip[t] == 1) std::swap(a, b);
        const auto& around = edge_triangles[undirected(a, b)];
        if (around.size() != 2) continue;  // boundary or non-manifold: no propagation
        const Eigen::Index u = around[0] == t ? around[1] : around[0];
        // A consistent neighbour runs b -> a.
        const int wanted = runs(u, b, a) ? 0 : 1;
        if (flip[u] < 0) {
          flip[u] = wanted;
          component.push_back(u);
          stack.push_back(u);
        } else if (flip[u] != wanted) {
          ok = false;
        }
      }
    }
    double kept = 0.0, turned = 0.0;
    for (const Eigen::Index t : component) (flip[t] == 1 ? turned : kept) += triangle_area(mesh, t);
    const int invert = turned > kept ? 1 : 0;  // keep what most of the area had
    for (const Eigen::Index t : component) {
      if ((flip[t] ^ invert) == 1) {
        std::swap(mesh.F(t, 1), mesh.F(t, 2));
        ++flipped;
      }
    }
  }
  if (orientable != nullptr) *orientable = ok;
  return flipped;
}

void refine_long_edges(TriMesh& mesh, double max_length) {
  if (!(max_length > 0.0)) return;
  std::map<Key, int> edge_curve;
  for (const EdgeTag& tag : mesh.edge_tags) edge_curve[undirected(tag.a, tag.b)] = tag.curve;
  std::vector<Eigen::Vector3d> V;
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) V.emplace_back(mesh.V.row(i));
  std::vector<std::array<int, 3>> F;
  std::vector<int> tags;
  for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
    F.push_back({mesh.F(t, 0), mesh.F(t, 1), mesh.F(t, 2)});
    tags.push_back(mesh.face_tags(t));
  }
  const double limit2 = max_length * max_length;
  while (true) {
    std::map<Key, int> midpoint;  // long edge -> its new midpoint vertex
    for (const auto& f : F) {
      for (int j = 0; j < 3; ++j) {
        const int a = f[j], b = f[(j + 1) % 3];
        if ((V[a] - V[b]).squaredNorm() > limit2 && !midpoint.count(undirected(a, b))) {
          midpoint[undirected(a, b)] = static_cast<int>(V.size());
          V.push_back(0.5 * (V[a] + V[b]));
        }
      }
    }
    if (midpoint.empty()) break;
    for (const auto& [edge, m] : midpoint) {
      const auto it = edge_curve.find(edge);
      if (it == edge_curve.end()) continue;
      const int curve = it->second;
      edge_curve.erase(it);
      edge_curve[undirected(edge.first, m)] = curve;
      edge_curve[undirected(m, edge.second)] = curve;
    }
    std::vector<std::array<int, 3>> next;
    std::vector<int> next_tags;
    const auto emit = [&](int a, int b, int c, int tag) {
      next.push_back({a, b, c});
      next_tags.push_back(tag);
    };
    for (size_t t = 0; t < F.size(); ++t) {
      const auto& f = F[t];
      std::array<int, 3> mid{};
      int splits = 0;
      for (int j = 0; j < 3; ++j) {
        const auto it = midpoint.find(undirected(f[j], f[(j + 1) % 3]));
        mid[j] = it == midpoint.end() ? -1 : it->second;
        splits += mid[j] >= 0;
      }
      const int tag = tags[t];
      if (splits == 0) {
        emit(f[0], f[1], f[2], tag);
      } else if (splits == 3) {
        emit(f[0], mid[0], mid[2], tag);
        emit(mid[0], f[1], mid[1], tag);
        emit(mid[2], mid[1], f[2], tag);
        emit(mid[0], mid[1], mid[2], tag);
      } else {
        // Rotate so that edge 0 (f0 -> f1) is split and, with two splits, edge 1 is the other.
        int r = 0;
        while (!(mid[r] >= 0 && (splits == 1 || mid[(r + 1) % 3] >= 0))) ++r;
        const int a = f[r], b = f[(r + 1) % 3], c = f[(r + 2) % 3];
        const int m0 = mid[r], m1 = mid[(r + 1) % 3];
        if (splits == 1) {
          emit(a, m0, c, tag);
          emit(m0, b, c, tag);
        } else {
          emit(m0, b, m1, tag);
          // Quad a-m0-m1-c: cut along its shorter diagonal.
          if ((V[a] - V[m1]).squaredNorm() < (V[m0] - V[c]).squaredNorm()) {
            emit(a, m0, m1, tag);
            emit(a, m1, c, tag);
          } else {
            emit(a, m0, c, tag);
            emit(m0, m1, c, tag);
          }
        }
      }
    }
    F.swap(next);
    tags.swap(next_tags);
  }
  mesh.V.resize(static_cast<Eigen::Index>(V.size()), 3);
  for (size_t i = 0; i < V.size(); ++i) mesh.V.row(static_cast<Eigen::Index>(i)) = V[i].transpose();
  mesh.F.resize(static_cast<Eigen::Index>(F.size()), 3);
  mesh.face_tags.resize(static_cast<Eigen::Index>(F.size()));
  for (size_t t = 0; t < F.size(); ++t) {
    for (int j = 0; j < 3; ++j) mesh.F(static_cast<Eigen::Index>(t), j) = F[t][j];
    mesh.face_tags(static_cast<Eigen::Index>(t)) = tags[t];
  }
  mesh.edge_tags.clear();
  for (const auto& [edge, curve] : edge_curve) mesh.edge_tags.push_back({edge.first, edge.second, curve});
}

void remove_unused_vertices(TriMesh& mesh) {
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
  mesh.V = V;
  std::vector<EdgeTag> tags;
  for (EdgeTag tag : mesh.edge_tags) {
    if (new_index[tag.a] < 0 || new_index[tag.b] < 0) continue;
    tag.a = new_index[tag.a];
    tag.b = new_index[tag.b];
    tags.push_back(tag);
  }
  mesh.edge_tags = tags;
}

void append(TriMesh& mesh, const TriMesh& part) {
  const int v0 = mesh.vertex_count(), f0 = mesh.triangle_count(), c0 = static_cast<int>(mesh.curves.size());
  mesh.V.conservativeResize(v0 + part.V.rows(), 3);
  mesh.V.bottomRows(part.V.rows()) = part.V;
  mesh.F.conservativeResize(f0 + part.F.rows(), 3);
  mesh.F.bottomRows(part.F.rows()) = part.F.array() + v0;
  mesh.face_tags.conservativeResize(f0 + part.F.rows());
  mesh.face_tags.tail(part.F.rows()) = part.face_tags;
  mesh.curves.insert(mesh.curves.end(), part.curves.begin(), part.curves.end());
  for (EdgeTag tag : part.edge_tags) mesh.edge_tags.push_back({tag.a + v0, tag.b + v0, tag.curve + c0});
}

double bbox_diagonal(const TriMesh& mesh) {
  if (mesh.V.rows() == 0) return 0.0;
  return (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).norm();
}

}  // namespace blankflat::cad_detail
