#pragma once
// Meshes for the sheet-preparation tests and benchmark, each built from an exact development
// (a planar domain wrapped onto a cylinder, or a grid on a surface of revolution), so their
// loops, shapes and flat blanks are known without the code under test.

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <vector>

#include "core/trimesh.hpp"

namespace blankflat::test {

inline constexpr double kPi = std::numbers::pi;

// ---- builders -------------------------------------------------------------------------------

using Poly = std::vector<Eigen::Vector2d>;

struct Planar {
  std::vector<Eigen::Vector2d> uv;
  std::vector<std::array<int, 3>> F;
};

inline Poly circle(Eigen::Vector2d c, double r, int n, bool clockwise = false) {
  Poly p;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * i / n * (clockwise ? -1.0 : 1.0);
    p.push_back(c + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return p;
}

// A slot (stadium) of length `len` between its end centres' outer ends, width 2r, along u.
inline Poly slot(Eigen::Vector2d c, double len, double r, int n_end) {
  Poly p;
  const double half = len / 2.0 - r;
  for (int i = 0; i <= n_end; ++i) {
    const double a = -kPi / 2 + kPi * i / n_end;
    p.push_back(c + Eigen::Vector2d(half + r * std::cos(a), r * std::sin(a)));
  }
  for (int i = 0; i <= n_end; ++i) {
    const double a = kPi / 2 + kPi * i / n_end;
    p.push_back(c + Eigen::Vector2d(-half + r * std::cos(a), r * std::sin(a)));
  }
  return p;
}

inline Poly rectangle(double w, double h, int nu, int nv) {
  Poly p;
  for (int i = 0; i < nu; ++i) p.push_back({w * i / nu, 0});
  for (int i = 0; i < nv; ++i) p.push_back({w, h * i / nv});
  for (int i = nu; i > 0; --i) p.push_back({w * i / nu, h});
  for (int i = nv; i > 0; --i) p.push_back({0, h * i / nv});
  return p;
}

// Constrained Delaunay mesh of a domain (first polygon the outside) with size bound h; the
// polygons' vertices are all kept and the holes are empty.
inline Planar mesh_domain(const std::vector<Poly>& polys,
                          const std::vector<Eigen::Vector2d>& hole_seeds, double h) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Tds = CGAL::Triangulation_data_structure_2<CGAL::Delaunay_mesh_vertex_base_2<K>,
                                                   CGAL::Delaunay_mesh_face_base_2<K>>;
  using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds>;
  using Criteria = CGAL::Delaunay_mesh_size_criteria_2<CDT>;
  CDT cdt;
  for (const Poly& p : polys)
    for (size_t i = 0; i < p.size(); ++i) {
      const auto& a = p[i];
      const auto& b = p[(i + 1) % p.size()];
      cdt.insert_constraint(K::Point_2(a.x(), a.y()), K::Point_2(b.x(), b.y()));
    }
  std::vector<K::Point_2> seeds;
  for (const auto& s : hole_seeds) seeds.emplace_back(s.x(), s.y());
  CGAL::refine_Delaunay_mesh_2(cdt, seeds.begin(), seeds.end(), Criteria(0.125, h));
  Planar out;
  std::map<CDT::Vertex_handle, int> index;
  for (auto v : cdt.finite_vertex_handles()) {
    index[v] = static_cast<int>(out.uv.size());
    out.uv.push_back({v->point().x(), v->point().y()});
  }
  for (auto f : cdt.finite_face_handles())
    if (f->is_in_domain())
      out.F.push_back({index[f->vertex(0)], index[f->vertex(1)], index[f->vertex(2)]});
  return out;
}

// The planar mesh mapped into 3D; `developed` receives each vertex's planar position.
template <class Map>
inline TriMesh embed(const Planar& p, Map map,
                     Eigen::Matrix<double, Eigen::Dynamic, 2>* developed = nullptr) {
  TriMesh m;
  // Drop vertices no triangle uses (inside the holes, if the mesher left any there).
  std::vector<int> used(p.uv.size(), -1);
  int n = 0;
  for (const auto& t : p.F)
    for (int v : t)
      if (used[v] < 0) used[v] = n++;
  m.V.resize(n, 3);
  for (size_t v = 0; v < p.uv.size(); ++v)
    if (used[v] >= 0) m.V.row(used[v]) = map(p.uv[v]).transpose();
  if (developed) {
    developed->resize(n, 2);
    for (size_t v = 0; v < p.uv.size(); ++v)
      if (used[v] >= 0) developed->row(used[v]) = p.uv[v].transpose();
  }
  m.F.resize(static_cast<int>(p.F.size()), 3);
  for (size_t f = 0; f < p.F.size(); ++f)
    for (int k = 0; k < 3; ++k) m.F(static_cast<int>(f), k) = used[p.F[f][k]];
  m.face_tags = Eigen::VectorXi::Zero(m.triangle_count());
  return m;
}

// Cylinder of radius R around z: developed u = R theta, v = z; normals point outwards.
inline auto on_cylinder(double R) {
  return [R](const Eigen::Vector2d& uv) {
    return Eigen::Vector3d(R * std::cos(uv.x() / R), R * std::sin(uv.x() / R), uv.y());
  };
}

// Cone patch: a planar domain placed away from the origin is rolled onto the cone of
// half-angle alpha (apex at the origin, axis z): polar (rho, phi) -> theta = phi / sin alpha,
// r = rho sin alpha, z = rho cos alpha. Isometric, so the domain is the exact development.
inline auto on_cone(double alpha) {
  return [alpha](const Eigen::Vector2d& p) {
    const double rho = p.norm();
    const double theta = std::atan2(p.y(), p.x()) / std::sin(alpha);
    const double r = rho * std::sin(alpha);
    return Eigen::Vector3d(r * std::cos(theta), r * std::sin(theta), rho * std::cos(alpha));
  };
}

// A developable patch with a 10 mm round hole and a 20 x 6 mm slot, and its development.
struct HolePatch {
  TriMesh mesh;
  Eigen::Matrix<double, Eigen::Dynamic, 2> developed;  ///< per vertex: exact flat position
  double hole_diameter = 10.0;
  double slot_length = 20.0;
};

// Domain [x0, x0 + w] x [0, h] with the hole at 1/3 and the slot at 2/3 of the width.
template <class Map>
inline HolePatch hole_patch(double x0, double w, double h, Map map) {
  HolePatch c;
  Poly outer = rectangle(w, h, 40, 24);
  for (auto& p : outer) p.x() += x0;
  const Eigen::Vector2d hole_at(x0 + w / 3, h / 2), slot_at(x0 + 2 * w / 3, h / 2);
  const Poly hole = circle(hole_at, c.hole_diameter / 2, 48, true);
  Poly sl = slot(slot_at, c.slot_length, 3.0, 12);
  std::reverse(sl.begin(), sl.end());
  const Planar p = mesh_domain({outer, hole, sl}, {hole_at, slot_at}, 2.5);
  c.mesh = embed(p, map, &c.developed);
  return c;
}

// Closed tube: n_theta columns around, rows every L / n_z; odd rows turned by half a column so
// that no chain of mesh edges runs along a generator (a seam over edges would zig-zag).
inline TriMesh closed_tube(double R, double L, int n_theta, int n_z) {
  TriMesh m;
  m.V.resize(n_theta * (n_z + 1), 3);
  for (int j = 0; j <= n_z; ++j)
    for (int i = 0; i < n_theta; ++i) {
      const double a = 2.0 * kPi * (i + 0.5 * (j % 2)) / n_theta;
      m.V.row(j * n_theta + i) << R * std::cos(a), R * std::sin(a), L * j / n_z;
    }
  std::vector<std::array<int, 3>> F;
  for (int j = 0; j < n_z; ++j)
    for (int i = 0; i < n_theta; ++i) {
      const int i1 = (i + 1) % n_theta;
      const int a = j * n_theta + i, b = j * n_theta + i1;
      const int c = (j + 1) * n_theta + i, d = (j + 1) * n_theta + i1;
      if (j % 2 == 0) {  // upper row sits half a column ahead
        F.push_back({a, b, c});
        F.push_back({b, d, c});
      } else {
        F.push_back({a, d, c});
        F.push_back({a, b, d});
      }
    }
  m.F.resize(static_cast<int>(F.size()), 3);
  for (size_t f = 0; f < F.size(); ++f) m.F.row(static_cast<int>(f)) << F[f][0], F[f][1], F[f][2];
  m.face_tags = Eigen::VectorXi::Zero(m.triangle_count());
  return m;
}

// Cone band: small-end radius r0, half-angle alpha (between axis and surface), slant length s.
inline TriMesh cone_band(double r0, double alpha, double s, int n_theta, int n_s) {
  TriMesh m;
  m.V.resize(n_theta * (n_s + 1), 3);
  for (int j = 0; j <= n_s; ++j)
    for (int i = 0; i < n_theta; ++i) {
      const double a = 2.0 * kPi * i / n_theta;
      const double t = s * j / n_s;
      const double r = r0 + t * std::sin(alpha);
      m.V.row(j * n_theta + i) << r * std::cos(a), r * std::sin(a), t * std::cos(alpha);
    }
  m.F.resize(2 * n_theta * n_s, 3);
  int f = 0;
  for (int j = 0; j < n_s; ++j)
    for (int i = 0; i < n_theta; ++i) {
      const int i1 = (i + 1) % n_theta;
      const int a = j * n_theta + i, b = j * n_theta + i1;
      const int c = (j + 1) * n_theta + i, d = (j + 1) * n_theta + i1;
      // Outward normals: (theta, slant) order is counter-clockwise seen from outside.
      m.F.row(f++) << a, b, d;
      m.F.row(f++) << a, d, c;
    }
  m.face_tags = Eigen::VectorXi::Zero(m.triangle_count());
  return m;
}

// Flat grid of nx x ny squares of size h at `origin` in the plane z = 0.
inline TriMesh flat_grid(Eigen::Vector3d origin, int nx, int ny, double hx, double hy) {
  TriMesh m;
  m.V.resize((nx + 1) * (ny + 1), 3);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      m.V.row(j * (nx + 1) + i) = (origin + Eigen::Vector3d(i * hx, j * hy, 0)).transpose();
  m.F.resize(2 * nx * ny, 3);
  int f = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      m.F.row(f++) << a, b, d;
      m.F.row(f++) << a, d, c;
    }
  m.face_tags = Eigen::VectorXi::Zero(m.triangle_count());
  return m;
}

inline TriMesh concat(const TriMesh& a, const TriMesh& b) {
  TriMesh m;
  m.V.resize(a.vertex_count() + b.vertex_count(), 3);
  m.V << a.V, b.V;
  m.F.resize(a.triangle_count() + b.triangle_count(), 3);
  m.F << a.F, (b.F.array() + a.vertex_count()).matrix();
  m.face_tags.resize(m.triangle_count());
  m.face_tags << a.face_tags, b.face_tags;
  return m;
}

// Unit cube [0,a]^3, two triangles per face, outward normals; the 12 cube edges are tagged as
// CAD edges 1..12 (lines).
inline TriMesh closed_box(double a) {
  TriMesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.V.row(i) << a * (i & 1), a * ((i >> 1) & 1), a * ((i >> 2) & 1);
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  m.F.resize(12, 3);
  m.face_tags.resize(12);
  for (int q = 0; q < 6; ++q) {
    m.F.row(2 * q) << quads[q][0], quads[q][1], quads[q][2];
    m.F.row(2 * q + 1) << quads[q][0], quads[q][2], quads[q][3];
    m.face_tags[2 * q] = m.face_tags[2 * q + 1] = q;
  }
  const int edges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                            {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (int e = 0; e < 12; ++e) {
    CadCurve c;
    c.cad_edge = e + 1;
    c.kind = CurveKind::line;
    m.curves.push_back(c);
    m.edge_tags.push_back({edges[e][0], edges[e][1], e});
  }
  return m;
}

inline double loop_length(const TriMesh& m, const std::vector<int>& loop) {
  double len = 0;
  for (size_t i = 0; i < loop.size(); ++i)
    len += (m.V.row(loop[(i + 1) % loop.size()]) - m.V.row(loop[i])).norm();
  return len;
}

inline int real_triangles(const TriMesh& m) {
  int n = 0;
  for (int f = 0; f < m.triangle_count(); ++f) n += m.face_tags[f] != kFillerTag;
  return n;
}

// ---- measuring flat patterns against developments ----

using Flat = Eigen::Matrix<double, Eigen::Dynamic, 2>;

inline double widest(const Flat& uv, const std::vector<int>& loop) {
  double d = 0.0;
  for (int a : loop)
    for (int b : loop) d = std::max(d, (uv.row(a) - uv.row(b)).norm());
  return d;
}

// Largest distance between the flat positions `uv` of a prepared sheet's input vertices
// (`source[v]` >= 0: input vertex of v) and their exact development, after the best rigid
// motion (2D Procrustes, reflection excluded).
inline double rigid_fit_error(const std::vector<int>& source, const Flat& uv,
                              const Flat& developed) {
  std::vector<int> rows;
  for (int v = 0; v < static_cast<int>(source.size()); ++v)
    if (source[v] >= 0) rows.push_back(v);
  Flat a(rows.size(), 2), b(rows.size(), 2);
  for (size_t i = 0; i < rows.size(); ++i) {
    a.row(i) = uv.row(rows[i]);
    b.row(i) = developed.row(source[rows[i]]);
  }
  const Eigen::RowVector2d ca = a.colwise().mean(), cb = b.colwise().mean();
  a.rowwise() -= ca;
  b.rowwise() -= cb;
  Eigen::JacobiSVD<Eigen::Matrix2d> svd(a.transpose() * b,
                                        Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix2d v = svd.matrixV();
  if ((v * svd.matrixU().transpose()).determinant() < 0) v.col(1) *= -1.0;
  const Eigen::Matrix2d rot = v * svd.matrixU().transpose();
  return ((a * rot.transpose()) - b).rowwise().norm().maxCoeff();
}

}  // namespace blankflat::test
