#include "cad/face_refine.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesher_no_edge_refinement_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cmath>
#include <list>
#include <map>
#include <set>

namespace blankflat::cad_detail {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<CDT>;
using Mesher = CGAL::Delaunay_mesher_no_edge_refinement_2<CDT, Criteria>;

double signed_area(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
}

// Faces reached from the outside across an odd number of boundary segments are the face.
void mark_by_nesting(CDT& cdt) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->set_in_domain(false);
  std::list<CDT::Face_handle> next_level{cdt.infinite_face()};
  std::map<CDT::Face_handle, int> level;
  level[cdt.infinite_face()] = 0;
  while (!next_level.empty()) {
    std::list<CDT::Face_handle> current;
    current.swap(next_level);
    while (!current.empty()) {
      const CDT::Face_handle f = current.front();
      current.pop_front();
      const int l = level[f];
      f->set_in_domain(l % 2 == 1);
      for (int i = 0; i < 3; ++i) {
        const CDT::Face_handle n = f->neighbor(i);
        if (level.count(n)) continue;
        const bool crossing = cdt.is_constrained(CDT::Edge(f, i));
        level[n] = crossing ? l + 1 : l;
        (crossing ? next_level : current).push_back(n);
      }
    }
  }
}
}  // namespace

RefinedFace refine_in_parameters(const FaceInParameters& face, double max_edge) {
  RefinedFace out;
  double input_area = 0.0;
  for (const auto& t : face.triangles) input_area += std::abs(signed_area(face.nodes[t[0]], face.nodes[t[1]], face.nodes[t[2]]));

  CDT cdt;
  std::vector<CDT::Vertex_handle> handle(face.nodes.size());
  for (size_t i = 0; i < face.nodes.size(); ++i) {
    handle[i] = cdt.insert(CDT::Point(face.nodes[i].x(), face.nodes[i].y()));
  }
  // Refinement adds vertices with an unset info(): tell them apart by handle.
  std::set<CDT::Vertex_handle> original;
  for (size_t i = face.nodes.size(); i-- > 0;) {
    handle[i]->info() = static_cast<int>(i);  // a duplicate keeps the first node's index
    original.insert(handle[i]);
  }
  for (const auto& s : face.boundary) {
    if (handle[s[0]] != handle[s[1]]) cdt.insert_constraint(handle[s[0]], handle[s[1]]);
  }
  mark_by_nesting(cdt);
  double domain_area = 0.0;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->is_in_domain()) domain_area += std::abs(CGAL::to_double(cdt.triangle(f).area()));
  }
  // An open boundary loop (gaps between pcurves) leaks the marking: keep the input triangles.
  if (std::abs(domain_area - input_area) > 1e-6 * std::max(input_area, 1e-30) || cdt.number_of_vertices() != face.nodes.size()) {
    out.triangles = face.triangles;
    return out;
  }

  Mesher mesher(cdt, Criteria(0.125, max_edge));
  mesher.init(true);
  for (size_t step = 0; step < face.max_added && !mesher.is_refinement_done(); ++step) mesher.step_by_step_refine_mesh();

  const int n = static_cast<int>(face.nodes.size());
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    if (!original.count(v)) {
      v->info() = n + static_cast<int>(out.added.size());
      out.added.emplace_back(v->point().x(), v->point().y());
    }
  }
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    out.triangles.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  }
  out.refined = true;
  return out;
}

}  // namespace blankflat::cad_detail
