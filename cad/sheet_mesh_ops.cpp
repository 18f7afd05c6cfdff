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

}  // namespace blankflat::cad_detail
