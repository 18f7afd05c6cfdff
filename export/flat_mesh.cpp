#include "export/flat_mesh.hpp"

#include <fmt/format.h>

#include <ostream>
#include <vector>

#include "mesh/atomic_file.hpp"
#include "mesh/error.hpp"

namespace blankflat {

using UV = Eigen::Matrix<double, Eigen::Dynamic, 2>;

namespace {

std::vector<int> written_triangles(const TriMesh& mesh, const UV& uv,
                                   const FlatMeshOptions& options) {
  if (uv.rows() != mesh.V.rows()) {
    throw Error(fmt::format("the flat positions have {} rows but the mesh has {} vertices",
                            uv.rows(), mesh.V.rows()));
  }
  const bool tagged = mesh.face_tags.size() == mesh.F.rows();
  std::vector<int> tris;
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    if (options.include_filler || !tagged || mesh.face_tags(t) != kFillerTag) tris.push_back(t);
  }
  return tris;
}

Eigen::Vector3d position(const TriMesh& mesh, const UV& uv, int v, const FlatMeshOptions& options) {
  if (options.positions == MeshPositions::flat) return {uv(v, 0), uv(v, 1), 0.0};
  return mesh.V.row(v).transpose();
}

}  // namespace

void write_flat_obj(const std::filesystem::path& path, const TriMesh& mesh, const UV& uv,
                    const FlatMeshOptions& options) {
  const std::vector<int> tris = written_triangles(mesh, uv, options);
  write_file_atomically(path, [&](std::ostream& out) {
    out << "# blankflat flat mesh: v = "
        << (options.positions == MeshPositions::flat ? "flat position (z = 0)" : "3D position")
        << ", vt = flat position, mm\n";
    for (int v = 0; v < mesh.vertex_count(); ++v) {
      const Eigen::Vector3d p = position(mesh, uv, v, options);
      out << fmt::format("v {:.9g} {:.9g} {:.9g}\n", p.x(), p.y(), p.z());
    }
    for (int v = 0; v < mesh.vertex_count(); ++v)
      out << fmt::format("vt {:.9g} {:.9g}\n", uv(v, 0), uv(v, 1));
    for (int t : tris) {
      const auto f = mesh.F.row(t);
      out << fmt::format("f {0}/{0} {1}/{1} {2}/{2}\n", f(0) + 1, f(1) + 1, f(2) + 1);
    }
  });
}

void write_flat_ply(const std::filesystem::path& path, const TriMesh& mesh, const UV& uv,
                    const FlatMeshOptions& options) {
  const std::vector<int> tris = written_triangles(mesh, uv, options);
  const bool tagged = mesh.face_tags.size() == mesh.F.rows();
  write_file_atomically(path, [&](std::ostream& out) {
    out << "ply\nformat ascii 1.0\ncomment blankflat flat mesh, mm; u v = flat position\n";
    out << "element vertex " << mesh.vertex_count() << "\n";
    out << "property double x\nproperty double y\nproperty double z\nproperty double u\nproperty "
           "double v\n";
    out << "element face " << tris.size() << "\n";
    out << "property list uchar int vertex_indices\nproperty int tag\nend_header\n";
    for (int v = 0; v < mesh.vertex_count(); ++v) {
      const Eigen::Vector3d p = position(mesh, uv, v, options);
      out << fmt::format("{:.9g} {:.9g} {:.9g} {:.9g} {:.9g}\n", p.x(), p.y(), p.z(), uv(v, 0),
                         uv(v, 1));
    }
    for (int t : tris) {
      const auto f = mesh.F.row(t);
      out << fmt::format("3 {} {} {} {}\n", f(0), f(1), f(2),
                         tagged ? mesh.face_tags(t) : kNoFaceTag);
    }
  });
}

}  // namespace blankflat
