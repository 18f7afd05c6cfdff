#pragma once
// What the flattening tests and bench_flatten measure against: parametric sheets meshed on a
// structured grid, and CGAL's ARAP and LSCM parameterizations of the same mesh.

#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_parameterization/ARAP_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/LSCM_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>

#include <Eigen/Core>
#include <functional>
#include <stdexcept>
#include <vector>

#include "core/trimesh.hpp"

namespace blankflat::reference {

using Layout = Eigen::Matrix<double, Eigen::Dynamic, 2>;

/// The sheet point(u, v) for (u, v) in [0, 1]^2 on an nu x nv vertex grid, each cell split
/// into two triangles along alternating diagonals, counter-clockwise in (u, v) (so the front is
/// the side of dP/du x dP/dv). Cells whose centre fails `keep` are left out, and so are the
/// vertices no kept cell uses.
inline TriMesh grid_surface(int nu, int nv,
                            const std::function<Eigen::Vector3d(double, double)>& point,
                            const std::function<bool(double, double)>& keep = {}) {
  std::vector<int> index(static_cast<std::size_t>(nu) * nv, -1);
  std::vector<Eigen::Vector3i> tris;
  auto at = [nu](int i, int j) { return j * nu + i; };
  for (int j = 0; j + 1 < nv; ++j)
    for (int i = 0; i + 1 < nu; ++i) {
      if (keep && !keep((i + 0.5) / (nu - 1), (j + 0.5) / (nv - 1))) continue;
      const int a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      if ((i + j) % 2 == 0) {
        tris.emplace_back(a, b, c);
        tris.emplace_back(a, c, d);
      } else {
        tris.emplace_back(a, b, d);
        tris.emplace_back(b, c, d);
      }
    }
  TriMesh m;
  for (auto& t : tris)
    for (int k = 0; k < 3; ++k) index[t[k]] = 0;
  int count = 0;  // kept vertices numbered in grid order, row by row
  for (auto& i : index)
    if (i == 0) i = count++;
  m.V.resize(count, 3);
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i)
      if (index[at(i, j)] >= 0)
        m.V.row(index[at(i, j)]) = point(double(i) / (nu - 1), double(j) / (nv - 1)).transpose();
  m.F.resize(static_cast<int>(tris.size()), 3);
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k) m.F(static_cast<int>(t), k) = index[tris[t][k]];
  m.face_tags = Eigen::VectorXi::Constant(m.F.rows(), kNoFaceTag);
  return m;
}

/// Total 3D area and flat area of the mesh's triangles.
inline std::pair<double, double> areas(const TriMesh& m, const Layout& uv) {
  double a3 = 0.0, a2 = 0.0;
  for (int t = 0; t < m.triangle_count(); ++t) {
    const Eigen::Vector3d p0 = m.V.row(m.F(t, 0)), p1 = m.V.row(m.F(t, 1)), p2 = m.V.row(m.F(t, 2));
    a3 += 0.5 * (p1 - p0).cross(p2 - p0).norm();
    const Eigen::Vector2d q0 = uv.row(m.F(t, 0)), q1 = uv.row(m.F(t, 1)), q2 = uv.row(m.F(t, 2));
    const Eigen::Vector2d e1 = q1 - q0, e2 = q2 - q0;
    a2 += 0.5 * std::abs(e1.x() * e2.y() - e1.y() * e2.x());
  }
  return {a3, a2};
}

enum class Peer { arap, lscm };

/// CGAL's free-border parameterization of `m` (which must be a disk). LSCM has no scale of its
/// own, so its layout is scaled to the 3D area; ARAP keeps the scale it finds.
inline Layout cgal_parameterize(const TriMesh& m, Peer peer) {
  using K = CGAL::Simple_cartesian<double>;
  using SM = CGAL::Surface_mesh<K::Point_3>;
  using VD = SM::Vertex_index;
  namespace SMP = CGAL::Surface_mesh_parameterization;
  SM sm;
  std::vector<VD> vs;
  vs.reserve(m.vertex_count());
  for (int i = 0; i < m.vertex_count(); ++i)
    vs.push_back(sm.add_vertex(K::Point_3(m.V(i, 0), m.V(i, 1), m.V(i, 2))));
  for (int t = 0; t < m.triangle_count(); ++t)
    if (sm.add_face(vs[m.F(t, 0)], vs[m.F(t, 1)], vs[m.F(t, 2)]) == SM::null_face())
      throw std::runtime_error("CGAL could not take a triangle of the mesh");
  const auto border = CGAL::Polygon_mesh_processing::longest_border(sm).first;
  auto uvmap = sm.add_property_map<VD, K::Point_2>("v:uv").first;
  const SMP::Error_code status =
      peer == Peer::arap ? SMP::parameterize(sm, SMP::ARAP_parameterizer_3<SM>(), border, uvmap)
                         : SMP::parameterize(sm, SMP::LSCM_parameterizer_3<SM>(), border, uvmap);
  if (status != SMP::OK)
    throw std::runtime_error(std::string("CGAL parameterization failed: ") +
                             SMP::get_error_message(status));
  Layout uv(m.vertex_count(), 2);
  for (int i = 0; i < m.vertex_count(); ++i) uv.row(i) << uvmap[vs[i]].x(), uvmap[vs[i]].y();
  if (peer == Peer::lscm) {
    const auto [a3, a2] = areas(m, uv);
    uv *= std::sqrt(a3 / a2);
  }
  return uv;
}

}  // namespace blankflat::reference
