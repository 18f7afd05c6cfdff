#pragma once
// Small meshes with known topology, built directly from their definition for the mesh tests.

#include <cmath>
#include <vector>

#include "core/trimesh.hpp"

namespace blankflat::test {

inline TriMesh make_mesh(const std::vector<Eigen::Vector3d>& points,
                         const std::vector<Eigen::Vector3i>& triangles) {
  TriMesh m;
  m.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i) m.V.row(static_cast<Eigen::Index>(i)) = points[i];
  m.F.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t i = 0; i < triangles.size(); ++i) {
    m.F.row(static_cast<Eigen::Index>(i)) = triangles[i];
  }
  m.face_tags = Eigen::VectorXi::Constant(m.F.rows(), kNoFaceTag);
  return m;
}

/// Rectangle [0, nx] x [0, ny] mm in the plane z = 0, unit cells split into two
/// counter-clockwise triangles: a disk with 2 nx ny triangles.
inline TriMesh grid(int nx, int ny) {
  std::vector<Eigen::Vector3d> p;
  std::vector<Eigen::Vector3i> f;
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) p.emplace_back(i, j, 0.0);
  }
  auto at = [nx](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      f.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      f.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
  return make_mesh(p, f);
}

/// Counter-clockwise ring of quads between radius r0 (inner) and r1 in z = 0 (annulus),
/// or, when `tube` is set, around the z axis between z = 0 and z = length at radius r1
/// (an open cylinder tube, outward facing).
inline TriMesh ring(int around, int across, double r0, double r1, bool tube = false,
                    double length = 0.0) {
  std::vector<Eigen::Vector3d> p;
  std::vector<Eigen::Vector3i> f;
  for (int j = 0; j <= across; ++j) {
    const double s = static_cast<double>(j) / across;
    for (int i = 0; i < around; ++i) {
      const double a = 2.0 * M_PI * i / around;
      if (tube) {
        p.emplace_back(r1 * std::cos(a), r1 * std::sin(a), s * length);
      } else {
        const double r = r0 + s * (r1 - r0);
        p.emplace_back(r * std::cos(a), r * std::sin(a), 0.0);
      }
    }
  }
  auto at = [around](int i, int j) { return j * around + i % around; };
  for (int j = 0; j < across; ++j) {
    for (int i = 0; i < around; ++i) {
      // In the annulus j grows outwards, on the tube upwards; both orders face +z / outwards.
      if (tube) {
        f.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
        f.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
      } else {
        f.emplace_back(at(i, j), at(i, j + 1), at(i + 1, j + 1));
        f.emplace_back(at(i, j), at(i + 1, j + 1), at(i + 1, j));
      }
    }
  }
  return make_mesh(p, f);
}

/// Signed area of a closed polygon of mesh vertices projected on z = 0.
inline double signed_area_xy(const TriMesh& m, const std::vector<int>& loop) {
  double a = 0.0;
  for (size_t i = 0; i < loop.size(); ++i) {
    const auto p = m.V.row(loop[i]);
    const auto q = m.V.row(loop[(i + 1) % loop.size()]);
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

}  // namespace blankflat::test
