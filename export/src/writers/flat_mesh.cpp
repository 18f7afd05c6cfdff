#include "export/flat_mesh.hpp"

#include <vector>

#include "flat_pattern_check.hpp"
#include "mesh/io.hpp"

namespace blankflat {

namespace {

// The mesh as written: its vertices where the options put them, its triangles without the
// filler unless asked for. Every vertex stays, so indices match the input mesh.
TriMesh written_mesh(const TriMesh& mesh, const VertexUV& uv, const FlatMeshOptions& options) {
  export_detail::check_flat_pattern(mesh, uv, "write");
  TriMesh out;
  out.V = mesh.V;
  if (options.positions == MeshPositions::flat) {
    out.V.leftCols(2) = uv;
    out.V.col(2).setZero();
  }
  std::vector<int> kept;
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    if (options.include_filler || !is_filler(mesh, t)) kept.push_back(t);
  }
  const bool tagged = mesh.face_tags.size() == mesh.F.rows();
  out.F.resize(static_cast<Eigen::Index>(kept.size()), 3);
  out.face_tags.resize(static_cast<Eigen::Index>(kept.size()));
  for (size_t i = 0; i < kept.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    out.F.row(row) = mesh.F.row(kept[i]);
    out.face_tags(row) = tagged ? mesh.face_tags(kept[i]) : kNoFaceTag;
  }
  return out;
}

}  // namespace

void write_flat_obj(const std::filesystem::path& path, const TriMesh& mesh, const VertexUV& uv,
                    const FlatMeshOptions& options) {
  write_mesh(path, written_mesh(mesh, uv, options), uv, {.format = MeshFormat::obj});
}

void write_flat_ply(const std::filesystem::path& path, const TriMesh& mesh, const VertexUV& uv,
                    const FlatMeshOptions& options) {
  write_mesh(path, written_mesh(mesh, uv, options), uv, {.format = MeshFormat::ply_ascii});
}

}  // namespace blankflat
