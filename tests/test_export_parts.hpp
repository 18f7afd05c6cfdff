#pragma once
// Flat test parts for the export tests: polygons with known area and perimeter, triangulated
// (CGAL constrained Delaunay) into a TriMesh lying in a plane, with CAD curve tags on the
// boundary edges where the test says what the edge is.

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/trimesh.hpp"

namespace blankflat::test {

using UV = Eigen::Matrix<double, Eigen::Dynamic, 2>;
inline constexpr double kPi = std::numbers::pi;

/// A closed polygon and, per edge i (points[i] -> points[i + 1]), the index of its CAD curve
/// in the part's curve list, or -1.
struct Loop {
  std::vector<Eigen::Vector2d> points;
  std::vector<int> curve;

  /// Appends points along a circular arc (end point excluded), all edges on `curve_id`.
  void arc(const Eigen::Vector2d& centre, double r, double from, double to, int segments,
           int curve_id) {
    for (int k = 0; k < segments; ++k) {
      const double a = from + (to - from) * k / segments;
      points.push_back(centre + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
      curve.push_back(curve_id);
    }
  }
  /// Appends one point whose outgoing edge lies on `curve_id`.
  void corner(const Eigen::Vector2d& p, int curve_id) {
    points.push_back(p);
    curve.push_back(curve_id);
  }
};

struct FlatPart {
  TriMesh mesh;
  UV uv;
};

inline bool inside_polygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& poly) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    if ((poly[i].y() > p.y()) != (poly[j].y() > p.y()) &&
        p.x() < (poly[j].x() - poly[i].x()) * (p.y() - poly[i].y()) / (poly[j].y() - poly[i].y()) +
                    poly[i].x()) {
      in = !in;
    }
  }
  return in;
}

/// Triangulates the region inside `outer` and outside `holes` (any orientation); V is the
/// plane z = 0 and uv its xy. Appends to `part` when it already holds a mesh (another blank).
inline void add_flat_part(FlatPart& part, const Loop& outer, const std::vector<Loop>& holes,
                          const std::vector<CadCurve>& curves, int face_tag = 0) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
  using Tds =
      CGAL::Triangulation_data_structure_2<Vb, CGAL::Constrained_triangulation_face_base_2<K>>;
  using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
  CDT cdt;
  const int base = static_cast<int>(part.mesh.V.rows());
  std::vector<Eigen::Vector2d> all;
  std::vector<const Loop*> loops = {&outer};
  for (const Loop& h : holes) loops.push_back(&h);
  const int curve_base = static_cast<int>(part.mesh.curves.size());
  for (const Loop* loop : loops) {
    std::vector<CDT::Vertex_handle> handles;
    for (const Eigen::Vector2d& p : loop->points) {
      auto v = cdt.insert(K::Point_2(p.x(), p.y()));
      v->info() = base + static_cast<int>(all.size());
      all.push_back(p);
      handles.push_back(v);
    }
    const size_t n = handles.size();
    for (size_t i = 0; i < n; ++i) {
      cdt.insert_constraint(handles[i], handles[(i + 1) % n]);
      if (loop->curve[i] >= 0) {
        part.mesh.edge_tags.push_back(
            {handles[i]->info(), handles[(i + 1) % n]->info(), curve_base + loop->curve[i]});
      }
    }
  }
  std::vector<Eigen::Vector3i> faces;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    const Eigen::Vector2d c = (all[f->vertex(0)->info() - base] + all[f->vertex(1)->info() - base] +
                               all[f->vertex(2)->info() - base]) /
                              3.0;
    bool keep = inside_polygon(c, outer.points);
    for (const Loop& h : holes) keep = keep && !inside_polygon(c, h.points);
    if (keep) faces.emplace_back(f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info());
  }
  const Eigen::Index nv = base + static_cast<Eigen::Index>(all.size());
  part.mesh.V.conservativeResize(nv, 3);
  part.uv.conservativeResize(nv, 2);
  for (size_t i = 0; i < all.size(); ++i) {
    part.mesh.V.row(base + static_cast<Eigen::Index>(i)) << all[i].x(), all[i].y(), 0.0;
    part.uv.row(base + static_cast<Eigen::Index>(i)) = all[i].transpose();
  }
  const Eigen::Index nf0 = part.mesh.F.rows();
  part.mesh.F.conservativeResize(nf0 + static_cast<Eigen::Index>(faces.size()), 3);
  part.mesh.face_tags.conservativeResize(part.mesh.F.rows());
  for (size_t i = 0; i < faces.size(); ++i) {
    part.mesh.F.row(nf0 + static_cast<Eigen::Index>(i)) = faces[i].transpose();
    part.mesh.face_tags(nf0 + static_cast<Eigen::Index>(i)) = face_tag;
  }
  for (const CadCurve& c : curves) part.mesh.curves.push_back(c);
}

inline CadCurve line_curve(int id) {
  CadCurve c;
  c.cad_edge = id;
  c.kind = CurveKind::line;
  return c;
}
inline CadCurve circle_curve(int id, const Eigen::Vector2d& centre, double r) {
  CadCurve c;
  c.cad_edge = id;
  c.kind = CurveKind::circle;
  c.centre = Eigen::Vector3d(centre.x(), centre.y(), 0.0);
  c.radius = r;
  return c;
}

/// The reference plate: a W x H rectangle with corners rounded to radius rc, a round hole of
/// radius rh and a slot (two half circles of radius rs, straight length ls), every edge tagged
/// with its CAD curve. Figures below are its exact area and cut lengths.
struct Plate {
  double w = 120.0, h = 80.0, rc = 8.0, rh = 10.0, rs = 5.0, ls = 20.0;
  Eigen::Vector2d hole{30.0, 40.0}, slot{80.0, 40.0};

  double area() const {
    return w * h - (4.0 - kPi) * rc * rc - kPi * rh * rh - (2.0 * rs * ls + kPi * rs * rs);
  }
  double outer_length() const { return 2.0 * (w + h) - 8.0 * rc + 2.0 * kPi * rc; }
  double hole_length() const { return 2.0 * kPi * rh; }
  double slot_length() const { return 2.0 * ls + 2.0 * kPi * rs; }

  FlatPart make(int segments_per_quarter = 16) const {
    std::vector<CadCurve> curves;
    Loop outer;
    const Eigen::Vector2d corners[4] = {{w - rc, rc}, {w - rc, h - rc}, {rc, h - rc}, {rc, rc}};
    for (int k = 0; k < 4; ++k) {
      // Corner arc k then the straight side after it, counter-clockwise from the bottom right.
      const double a0 = -kPi / 2.0 + k * kPi / 2.0;
      curves.push_back(circle_curve(static_cast<int>(curves.size()) + 1, corners[k], rc));
      outer.arc(corners[k], rc, a0, a0 + kPi / 2.0, segments_per_quarter,
                static_cast<int>(curves.size()) - 1);
      curves.push_back(line_curve(static_cast<int>(curves.size()) + 1));
      outer.corner(
          corners[k] + rc * Eigen::Vector2d(std::cos(a0 + kPi / 2.0), std::sin(a0 + kPi / 2.0)),
          static_cast<int>(curves.size()) - 1);
    }
    Loop round;
    curves.push_back(circle_curve(static_cast<int>(curves.size()) + 1, hole, rh));
    round.arc(hole, rh, 0.0, 2.0 * kPi, 4 * segments_per_quarter,
              static_cast<int>(curves.size()) - 1);
    Loop slot_loop;
    const Eigen::Vector2d right = slot + Eigen::Vector2d(ls / 2.0, 0.0);
    const Eigen::Vector2d left = slot - Eigen::Vector2d(ls / 2.0, 0.0);
    curves.push_back(circle_curve(static_cast<int>(curves.size()) + 1, right, rs));
    slot_loop.arc(right, rs, -kPi / 2.0, kPi / 2.0, 2 * segments_per_quarter,
                  static_cast<int>(curves.size()) - 1);
    curves.push_back(line_curve(static_cast<int>(curves.size()) + 1));
    slot_loop.corner(right + Eigen::Vector2d(0.0, rs), static_cast<int>(curves.size()) - 1);
    curves.push_back(circle_curve(static_cast<int>(curves.size()) + 1, left, rs));
    slot_loop.arc(left, rs, kPi / 2.0, 3.0 * kPi / 2.0, 2 * segments_per_quarter,
                  static_cast<int>(curves.size()) - 1);
    curves.push_back(line_curve(static_cast<int>(curves.size()) + 1));
    slot_loop.corner(left - Eigen::Vector2d(0.0, rs), static_cast<int>(curves.size()) - 1);
    FlatPart part;
    add_flat_part(part, outer, {round, slot_loop}, curves);
    return part;
  }
};

/// Rotates the flat positions by `angle` (radians) about the origin and shifts them.
inline UV moved(const UV& uv, double angle, const Eigen::Vector2d& shift) {
  UV out(uv.rows(), 2);
  const Eigen::Rotation2Dd r(angle);
  for (Eigen::Index i = 0; i < uv.rows(); ++i)
    out.row(i) = (r * uv.row(i).transpose() + shift).transpose();
  return out;
}

}  // namespace blankflat::test
