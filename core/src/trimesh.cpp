#include "core/trimesh.hpp"

namespace blankflat {

void append_mesh(TriMesh& mesh, const TriMesh& part) {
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

}  // namespace blankflat
