#include "face_refine.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesher_no_edge_refinement_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <list>
#include <map>
#include <optional>
#include <set>

#include "core/edge_key.hpp"
#include "core/geometry.hpp"

namespace blankflat::cad_detail {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<CDT>;
using Mesher = CGAL::Delaunay_mesher_no_edge_refinement_2<CDT, Criteria>;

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
  for (const auto& t : face.triangles) {
    input_area += 0.5 * std::abs(orient2d(face.nodes[t[0]], face.nodes[t[1]], face.nodes[t[2]]));
  }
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
  // An open boundary loop (gaps between pcurves) leaks the marking, which leaves some
  // boundary segment with the face on both sides or on neither: keep the input triangles.
  // Boundary segments that cross each other add vertices. The area may differ from the input
  // triangles' by the slivers between their chords and the nodes added on the edges, never
  // by a whole region. Nodes repeated at one place (a seam's node added at the period's other end,
  // where BRepMesh already had one) are one vertex.
  std::set<std::pair<double, double>> places;
  for (const Eigen::Vector2d& p : face.nodes) places.emplace(p.x(), p.y());
  bool closed = cdt.number_of_vertices() == places.size();
  for (auto e = cdt.finite_edges_begin(); closed && e != cdt.finite_edges_end(); ++e) {
    if (!cdt.is_constrained(*e)) continue;
    const CDT::Face_handle f = e->first, g = f->neighbor(e->second);
    closed = f->is_in_domain() != g->is_in_domain();
  }
  double domain_area = 0.0;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->is_in_domain()) domain_area += std::abs(CGAL::to_double(cdt.triangle(f).area()));
  }
  if (!closed || !(std::abs(domain_area - input_area) <= 1e-3 * input_area)) {
    out.triangles = face.triangles;
    return out;
  }

  if (face.max_added > 0) {
    Mesher mesher(cdt, Criteria(0.125, max_edge));
    mesher.init(true);
    for (size_t step = 0; step < face.max_added && !mesher.is_refinement_done(); ++step)
      mesher.step_by_step_refine_mesh();
  }

  const int n = static_cast<int>(face.nodes.size());
  for (size_t i = 0; i < face.nodes.size(); ++i) {
    if (handle[i]->info() != static_cast<int>(i))
      out.merged.push_back({static_cast<int>(i), handle[i]->info()});
  }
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

namespace {

// Cuts triangle t (counter-clockwise) at the longest of its edges that have a midpoint, then
// each half at the rest, and appends the pieces.
void cut_at_midpoints(const std::array<int, 3>& t, const std::map<EdgeKey, int>& midpoint,
                      const std::vector<Eigen::Vector3d>& points,
                      std::vector<std::array<int, 3>>& out) {
  int cut = -1, middle = -1;
  double longest = -1.0;
  for (int j = 0; j < 3; ++j) {
    const int a = t[j], b = t[(j + 1) % 3];
    const auto it = midpoint.find(edge_key(a, b));
    if (it == midpoint.end()) continue;
    const double length = (points[a] - points[b]).squaredNorm();
    if (length > longest) longest = length, cut = j, middle = it->second;
  }
  if (cut < 0) {
    out.push_back(t);
    return;
  }
  const int a = t[cut], b = t[(cut + 1) % 3], c = t[(cut + 2) % 3];
  cut_at_midpoints({a, middle, c}, midpoint, points, out);
  cut_at_midpoints({middle, b, c}, midpoint, points, out);
}
}  // namespace

namespace {
// Node `a`'s parameters moved by whole periods to lie nearest `near`: BRepMesh's triangles on
// a periodic face may join nodes given at both ends of the period.
Eigen::Vector2d unwrapped(const SurfaceTriangles& face, int a, const Eigen::Vector2d& near) {
  Eigen::Vector2d uv = face.uv[a];
  for (int i = 0; i < 2; ++i) {
    if (face.period[i] > 0.0)
      uv[i] -= face.period[i] * std::round((uv[i] - near[i]) / face.period[i]);
  }
  return uv;
}

// The smallest angle's cosine, in 3D: the larger, the worse the triangle.
double worst_cosine(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  double worst = -1.0;
  const Eigen::Vector3d* p[3] = {&a, &b, &c};
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d u = *p[(j + 1) % 3] - *p[j], v = *p[(j + 2) % 3] - *p[j];
    const double norms = u.norm() * v.norm();
    worst = std::max(worst, norms > 0.0 ? u.dot(v) / norms : 1.0);
  }
  return worst;
}
}  // namespace

bool triangulate_polygon(const std::vector<int>& ring, const SurfaceTriangles& face,
                         std::vector<std::array<int, 3>>& out) {
  if (ring.empty()) return false;
  std::map<int, Eigen::Vector2d> place;  // the ring's nodes, within one period of its first
  for (const int node : ring) place.emplace(node, unwrapped(face, node, face.uv[ring.front()]));
  std::vector<int> left = ring;
  double sense = 0.0;
  for (size_t i = 0; i < left.size(); ++i) {
    sense +=
        orient2d(Eigen::Vector2d::Zero(), place.at(left[i]), place.at(left[(i + 1) % left.size()]));
  }
  if (left.size() < 3 || sense == 0.0) return false;
  const double sign = sense > 0.0 ? 1.0 : -1.0;
  std::vector<std::array<int, 3>> cut;
  while (left.size() > 3) {
    const size_t n = left.size();
    size_t best = n;
    double best_cosine = 2.0;
    for (size_t i = 0; i < n; ++i) {
      const int a = left[(i + n - 1) % n], b = left[i], c = left[(i + 1) % n];
      const Eigen::Vector2d &pa = place.at(a), &pb = place.at(b), &pc = place.at(c);
      if (sign * orient2d(pa, pb, pc) <= 0.0) continue;  // not convex here
      bool empty = true;
      for (size_t k = 0; k < n && empty; ++k) {
        const int q = left[k];
        if (q == a || q == b || q == c) continue;
        const Eigen::Vector2d& pq = place.at(q);
        empty = !(sign * orient2d(pa, pb, pq) >= 0.0 && sign * orient2d(pb, pc, pq) >= 0.0 &&
                  sign * orient2d(pc, pa, pq) >= 0.0);
      }
      if (!empty) continue;
      const double cosine = worst_cosine(face.points[a], face.points[b], face.points[c]);
      if (cosine < best_cosine) best_cosine = cosine, best = i;
    }
    if (best == n) return false;
    cut.push_back({left[(best + n - 1) % n], left[best], left[(best + 1) % n]});
    left.erase(left.begin() + static_cast<std::ptrdiff_t>(best));
  }
  if (sign * orient2d(place.at(left[0]), place.at(left[1]), place.at(left[2])) <= 0.0)
    return false;  // it crossed itself
  cut.push_back({left[0], left[1], left[2]});
  out.insert(out.end(), cut.begin(), cut.end());
  return true;
}

bool has_sliver(const SurfaceTriangles& face) {
  for (const auto& t : face.triangles) {
    const Eigen::Vector3d &a = face.points[t[0]], &b = face.points[t[1]], &c = face.points[t[2]];
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const double shortest = std::min({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    if (shortest > 0.0 && is_thin((b - a).cross(c - a).norm(), longest, kThinTriangle)) return true;
  }
  return false;
}

namespace {
// Where node `a` stands in the parameter plane on its way to `towards`.
Eigen::Vector2d end_towards(const SurfaceTriangles& face, int a, const Eigen::Vector2d& towards) {
  const auto pole = face.poles.find(a);
  if (pole == face.poles.end()) return unwrapped(face, a, towards);
  const auto& [p, q] = pole->second;
  const Eigen::Vector2d d = q - p;
  const double t =
      d.squaredNorm() > 0.0 ? std::clamp((towards - p).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
  return p + t * d;
}
}  // namespace

bool turns_over(const SurfaceTriangles& face,
                const std::function<Eigen::Vector3d(const Eigen::Vector2d&)>& normal_at) {
  size_t along = 0, against = 0;
  for (const auto& t : face.triangles) {
    const Eigen::Vector3d &a = face.points[t[0]], &b = face.points[t[1]], &c = face.points[t[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (!(n.norm() > 0.0)) continue;
    const auto reference =
        std::find_if(t.begin(), t.end(), [&](int k) { return !face.poles.count(k); });
    if (reference == t.end()) continue;
    const Eigen::Vector2d near = face.uv[*reference];
    const Eigen::Vector2d middle = (end_towards(face, t[0], near) + end_towards(face, t[1], near) +
                                    end_towards(face, t[2], near)) /
                                   3.0;
    const double side = n.dot(normal_at(middle));
    if (side > 0.0) ++along;
    if (side < 0.0) ++against;
  }
  return along > 0 && against > 0;
}

bool split_long_edges(SurfaceTriangles& face, double max_edge, size_t max_added,
                      const std::function<Eigen::Vector3d(const Eigen::Vector2d&)>& surface_at) {
  const size_t first_added = face.points.size();
  const double limit = max_edge * max_edge;
  const auto length = [&face](const EdgeKey& e) {
    return (face.points[key_lo(e)] - face.points[key_hi(e)]).squaredNorm();
  };
  // The boundary (edges on one triangle) as it is given: splitting never makes more of it.
  std::set<EdgeKey> fixed;
  {
    std::map<EdgeKey, int> uses;
    for (const auto& t : face.triangles) {
      for (int j = 0; j < 3; ++j) ++uses[edge_key(t[j], t[(j + 1) % 3])];
    }
    for (const auto& [e, n] : uses) {
      if (n == 1 || face.on_edges.count({key_lo(e), key_hi(e)}) > 0) fixed.insert(e);
    }
  }
  // Plenty for any face: each pass halves the long edges.
  for (int pass = 0; pass < 64; ++pass) {
    std::map<EdgeKey, std::vector<int>> on_edge;  // the triangles on each edge
    for (size_t t = 0; t < face.triangles.size(); ++t) {
      for (int j = 0; j < 3; ++j)
        on_edge[edge_key(face.triangles[t][j], face.triangles[t][(j + 1) % 3])].push_back(
            static_cast<int>(t));
    }
    const auto splittable = [&fixed](const EdgeKey& e) { return fixed.count(e) == 0; };
    // A triangle on a boundary edge longer than the limit cannot have its other edges much
    // shorter: it allows them, and so their other triangles, as long.
    std::vector<double> allowed(face.triangles.size(), limit);
    for (size_t t = 0; t < face.triangles.size(); ++t) {
      for (int j = 0; j < 3; ++j) {
        const EdgeKey e = edge_key(face.triangles[t][j], face.triangles[t][(j + 1) % 3]);
        if (!splittable(e)) allowed[t] = std::max(allowed[t], length(e));
      }
    }
    std::map<EdgeKey, int> midpoint;
    // triangles on an edge to split, whose longest edge must be split too
    std::vector<int> waiting;
    for (const auto& [e, triangles] : on_edge) {
      double allowance = limit;
      for (const int t : triangles) allowance = std::max(allowance, allowed[t]);
      if (splittable(e) && length(e) > allowance) {
        midpoint.emplace(e, -1);
        waiting.insert(waiting.end(), triangles.begin(), triangles.end());
      }
    }
    if (midpoint.empty()) return true;
    while (!waiting.empty()) {
      const auto& t = face.triangles[waiting.back()];
      waiting.pop_back();
      std::optional<EdgeKey> longest;
      for (int j = 0; j < 3; ++j) {
        const EdgeKey e = edge_key(t[j], t[(j + 1) % 3]);
        if (splittable(e) && (!longest || length(e) > length(*longest))) longest = e;
      }
      if (longest && midpoint.emplace(*longest, -1).second) {
        const std::vector<int>& next = on_edge.at(*longest);
        waiting.insert(waiting.end(), next.begin(), next.end());
      }
    }
    if (face.points.size() - first_added + midpoint.size() > max_added) return false;
    for (auto& [e, node] : midpoint) {
      const int lo = key_lo(e), hi = key_hi(e);
      const Eigen::Vector2d& b = face.uv[hi];
      const Eigen::Vector2d a = end_towards(face, lo, b);
      const Eigen::Vector2d uv = 0.5 * (a + end_towards(face, hi, a));
      const Eigen::Vector3d point = surface_at(uv);
      // The middle in parameters should be near the middle on the surface; where it is not,
      // the parameters are too uneven for splitting to converge.
      const double half = 0.8 * std::sqrt(length(e));
      if (!((point - face.points[lo]).norm() < half && (point - face.points[hi]).norm() < half))
        return false;
      node = static_cast<int>(face.points.size());
      face.uv.push_back(uv);
      face.points.push_back(point);
    }
    std::vector<std::array<int, 3>> cut;
    cut.reserve(face.triangles.size() * 2);
    for (const auto& t : face.triangles) cut_at_midpoints(t, midpoint, face.points, cut);
    face.triangles = std::move(cut);
  }
  return false;
}

}  // namespace blankflat::cad_detail
