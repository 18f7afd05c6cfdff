#include "holes.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>
#include <stdexcept>

namespace blankflat::sheet_detail {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;
}  // namespace

double enclosed_curvature(const std::vector<double>& angle_sum, const std::vector<int>& loop) {
  double turning = 0.0;
  for (int v : loop) turning += std::numbers::pi - angle_sum[v];
  return 2.0 * std::numbers::pi + turning;
}

double loop_length(const SheetWork& w, const std::vector<int>& loop) {
  double len = 0.0;
  for (size_t i = 0; i < loop.size(); ++i)
    len += (w.V[loop[(i + 1) % loop.size()]] - w.V[loop[i]]).norm();
  return len;
}

int close_short_loops(SheetWork& w, const std::vector<std::vector<int>>& loops, double min_length) {
  if (!(min_length > 0.0)) return 0;
  const auto ef = edge_faces(w);
  int closed = 0;
  for (const auto& loop : loops) {
    if (loop.size() < 3 || loop_length(w, loop) >= min_length) continue;
    const auto it = ef.find(edge_key(loop[0], loop[1]));
    const int tag = it != ef.end() ? w.face_tag[it->second.front()] : kNoFaceTag;
    // The loop runs with the sheet on its left, so the patch runs each loop edge backwards.
    for (size_t i = 1; i + 1 < loop.size(); ++i) {
      const std::array<int, 3> t{loop[0], loop[i + 1], loop[i]};
      if (is_degenerate(w, t)) continue;
      w.F.push_back(t);
      w.face_tag.push_back(tag);
    }
    ++closed;
  }
  return closed;
}

int fill_holes(SheetWork& w, const std::vector<std::vector<int>>& loops) {
  if (loops.empty()) return 0;
  Mesh sm;
  for (const auto& p : w.V) sm.add_vertex(Kernel::Point_3(p.x(), p.y(), p.z()));
  for (const auto& t : w.F) {
    const auto f =
        sm.add_face(Mesh::Vertex_index(t[0]), Mesh::Vertex_index(t[1]), Mesh::Vertex_index(t[2]));
    if (f == Mesh::null_face()) throw std::logic_error("fill_holes: the sheet is not manifold");
  }
  const auto vertices_before = sm.number_of_vertices();
  const auto faces_before = sm.number_of_faces();
  for (const auto& loop : loops) {
    // The sheet's triangles run loop[0] -> loop[1]; the border halfedge runs the other way.
    const auto h = sm.halfedge(Mesh::Vertex_index(loop[1]), Mesh::Vertex_index(loop[0]));
    if (h == Mesh::null_halfedge() || !sm.is_border(h))
      throw std::logic_error("fill_holes: loop is not a boundary of the sheet");
    std::vector<Mesh::Face_index> faces;
    std::vector<Mesh::Vertex_index> added;
    PMP::triangulate_refine_and_fair_hole(sm, h, std::back_inserter(faces),
                                          std::back_inserter(added),
                                          CGAL::parameters::fairing_continuity(1));
  }
  // Only patch elements are removed or added while filling, so w's own vertices and faces
  // keep their indices and the patches' ones come after them.
  // Remeshing leaves removed elements behind, so indices can exceed the live counts.
  std::size_t slots = 0;
  for (auto v : sm.vertices()) slots = std::max<std::size_t>(slots, v.idx() + 1);
  std::vector<int> index(slots, -1);
  for (auto v : sm.vertices()) {
    if (v.idx() < vertices_before) {
      index[v.idx()] = static_cast<int>(v.idx());
      continue;
    }
    const auto& p = sm.point(v);
    index[v.idx()] = w.add_vertex(Eigen::Vector3d(p.x(), p.y(), p.z()));
  }
  int added = 0;
  for (auto f : sm.faces()) {
    if (f.idx() < faces_before) continue;
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : sm.vertices_around_face(sm.halfedge(f))) t[k++] = index[v.idx()];
    w.F.push_back(t);
    w.face_tag.push_back(kFillerTag);
    ++added;
  }
  return added;
}

}  // namespace blankflat::sheet_detail
