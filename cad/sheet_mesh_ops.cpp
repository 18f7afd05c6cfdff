#include "cad/sheet_mesh_ops.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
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
    for (int j = 0; j < 3; ++j)
      edge_triangles[undirected(mesh.F(t, j), mesh.F(t, (j + 1) % 3))].push_back(t);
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

int strongly_curved_vertices(const TriMesh& mesh) {
  std::map<Key, int> uses;
  std::vector<double> angles(static_cast<size_t>(mesh.V.rows()), 0.0);
  for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
    for (int j = 0; j < 3; ++j) {
      const int a = mesh.F(t, j), b = mesh.F(t, (j + 1) % 3), c = mesh.F(t, (j + 2) % 3);
      ++uses[undirected(a, b)];
      const Eigen::Vector3d u = mesh.V.row(b) - mesh.V.row(a), v = mesh.V.row(c) - mesh.V.row(a);
      angles[a] += std::atan2(u.cross(v).norm(), u.dot(v));
    }
  }
  std::vector<char> boundary(angles.size(), 0);
  for (const auto& [edge, count] : uses) {
    if (count != 2) boundary[edge.first] = boundary[edge.second] = 1;
  }
  int count = 0;
  for (size_t v = 0; v < angles.size(); ++v) {
    if (!boundary[v] && angles[v] > 0.0 && std::abs(angles[v] - 2.0 * M_PI) > 0.5) ++count;
  }
  return count;
}

void append(TriMesh& mesh, const TriMesh& part) {
  const int v0 = mesh.vertex_count(), f0 = mesh.triangle_count(),
            c0 = static_cast<int>(mesh.curves.size());
  mesh.V.conservativeResize(v0 + part.V.rows(), 3);
  mesh.V.bottomRows(part.V.rows()) = part.V;
  mesh.F.conservativeResize(f0 + part.F.rows(), 3);
  mesh.F.bottomRows(part.F.rows()) = part.F.array() + v0;
  mesh.face_tags.conservativeResize(f0 + part.F.rows());
  mesh.face_tags.tail(part.F.rows()) = part.face_tags;
  mesh.curves.insert(mesh.curves.end(), part.curves.begin(), part.curves.end());
  mesh.charts.insert(mesh.charts.end(), part.charts.begin(), part.charts.end());
  for (EdgeTag tag : part.edge_tags)
    mesh.edge_tags.push_back({tag.a + v0, tag.b + v0, tag.curve + c0});
}

}  // namespace blankflat::cad_detail
