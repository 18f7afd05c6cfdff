#include "occt_weld.hpp"

#include <BRepAdaptor_Curve.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepLProp_SLProps.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <Eigen/Dense>
#include <Geom2d_Curve.hxx>
#include <Poly_PolygonOnTriangulation.hxx>
#include <Poly_Triangulation.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Vertex.hxx>
#include <cmath>
#include <gp_Circ.hxx>
#include <map>
#include <unordered_map>

#include "core/trimesh.hpp"
#include "face_refine.hpp"

namespace blankflat::cad_detail {

namespace {

using Key = std::pair<int, int>;
Key undirected(int a, int b) { return a < b ? Key{a, b} : Key{b, a}; }

CadCurve curve_of(const TopoDS_Edge& edge, int index) {
  CadCurve curve;
  curve.cad_edge = index;
  BRepAdaptor_Curve adaptor(edge);
  switch (adaptor.GetType()) {
    case GeomAbs_Line:
      curve.kind = CurveKind::line;
      break;
    case GeomAbs_Circle: {
      const gp_Circ circle = adaptor.Circle();
      curve.kind = CurveKind::circle;
      const gp_Pnt c = circle.Location();
      const gp_Dir d = circle.Axis().Direction();
      curve.centre = {c.X(), c.Y(), c.Z()};
      curve.axis = {d.X(), d.Y(), d.Z()};
      curve.radius = circle.Radius();
      break;
    }
    default:
      curve.kind = CurveKind::other;
      break;
  }
  return curve;
}

// A node of one face while it is being welded: its place in 3D and in the face's parameters.
struct Node {
  gp_Pnt p;
  gp_Pnt2d uv;
};

}  // namespace

TriMesh weld_faces(const std::vector<TopoDS_Face>& faces, const std::vector<int>& tags,
                   const EdgeNumber& number_of, const Refinement& refinement,
                   std::vector<int>* skipped, std::vector<std::string>& warnings) {
  TopTools_IndexedMapOfShape edge_map, vertex_map;
  for (const TopoDS_Face& face : faces) {
    TopExp::MapShapes(face, TopAbs_EDGE, edge_map);
    TopExp::MapShapes(face, TopAbs_VERTEX, vertex_map);
  }
  std::vector<gp_Pnt> raw;  // vertex positions on the CAD surfaces
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> triangle_tags;
  std::vector<int> vertex_global(vertex_map.Extent() + 1, -1);
  std::map<Key, int> edge_node_global;  // (CAD edge, position along its refined polygon) -> vertex
  std::map<Key, int> segment_edge;      // mesh edge on a CAD edge -> that edge's index
  int mismatches = 0, unrefined = 0;
  if (skipped != nullptr) skipped->clear();
  double scale = 0.0;  // a length of the part, for the weld check below
  const double max_edge = refinement.max_edge;

  for (size_t k = 0; k < faces.size(); ++k) {
    const TopoDS_Face& face = faces[k];
    TopLoc_Location location;
    const Handle(Poly_Triangulation)& tri = BRep_Tool::Triangulation(face, location);
    if (tri.IsNull() || tri->NbTriangles() == 0) {
      if (skipped != nullptr) skipped->push_back(static_cast<int>(k));
      continue;
    }
    const gp_Trsf trsf = location.Transformation();
    const bool has_uv = tri->HasUVNodes();
    const bool refine = max_edge > 0.0 && has_uv;
    const BRepAdaptor_Surface surface(face);
    std::vector<Node> nodes(static_cast<size_t>(tri->NbNodes()));
    for (int i = 1; i <= tri->NbNodes(); ++i) {
      nodes[i - 1] = {tri->Node(i).Transformed(trsf), has_uv ? tri->UVNode(i) : gp_Pnt2d()};
    }
    if (scale == 0.0 && nodes.size() > 1) scale = nodes.front().p.Distance(nodes.back().p);
    std::vector<int> global(nodes.size(), -1);
    std::vector<std::array<int, 2>> boundary;  // face-local node pairs along its edges
    // original triangulation edge -> nodes added on it, from .first
    std::map<Key, std::vector<int>> inserted;
    // node on a degenerated edge -> its parameter segment
    std::map<int, std::array<Eigen::Vector2d, 2>> poles;

    for (TopExp_Explorer ex(face, TopAbs_EDGE); ex.More(); ex.Next()) {
      const TopoDS_Edge& edge = TopoDS::Edge(ex.Current());
      const Handle(Poly_PolygonOnTriangulation)& polygon =
          BRep_Tool::PolygonOnTriangulation(edge, tri, location);
      if (polygon.IsNull()) continue;
      const int edge_index = edge_map.FindIndex(edge);
      const int n = polygon->NbNodes();
      TopoDS_Vertex first, last;  // in the edge's own parameter sense
      TopExp::Vertices(edge, first, last);
      const bool degenerated = BRep_Tool::Degenerated(edge);
      if (degenerated && has_uv) {
        const gp_Pnt2d a = nodes[polygon->Node(1) - 1].uv, b = nodes[polygon->Node(n) - 1].uv;
        for (int i = 1; i <= n; ++i)
          poles[polygon->Node(i) - 1] = {Eigen::Vector2d(a.X(), a.Y()),
                                         Eigen::Vector2d(b.X(), b.Y())};
      }
      // Polygon order is normally the edge's parameter order; trust the geometry.
      bool backwards = false;
      if (!first.IsNull() && !last.IsNull() && !first.IsSame(last)) {
        const gp_Pnt start = nodes[polygon->Node(1) - 1].p;
        backwards = start.Distance(BRep_Tool::Pnt(last)) < start.Distance(BRep_Tool::Pnt(first));
      } else if (polygon->HasParameters()) {
        backwards = polygon->Parameter(1) > polygon->Parameter(n);
      }
      // The edge's nodes in parameter order, with nodes added where a segment is too long.
      // The split depends on the edge alone, so every face on it splits it the same way.
      std::vector<int> sequence;
      const bool split = refine && !degenerated && polygon->HasParameters();
      BRepAdaptor_Curve curve;
      double pc_first = 0.0, pc_last = 0.0;
      Handle(Geom2d_Curve) pcurve;
      if (split) {
        curve.Initialize(edge);
        pcurve = BRep_Tool::CurveOnSurface(edge, face, pc_first, pc_last);
      }
      for (int pos = 0; pos < n; ++pos) {
        const int i = backwards ? n - pos : pos + 1;
        const int node = polygon->Node(i) - 1;
        if (split && !pcurve.IsNull() && pos > 0) {
          const int i_prev = backwards ? i + 1 : i - 1;
          const double t0 = polygon->Parameter(i_prev), t1 = polygon->Parameter(i);
          const int pieces =
              static_cast<int>(std::ceil(curve.Value(t0).Distance(curve.Value(t1)) / max_edge));
          std::vector<int>& added = inserted[Key{polygon->Node(i_prev) - 1, node}];
          for (int j = 1; j < pieces; ++j) {
            const double t = t0 + (t1 - t0) * j / pieces;
            nodes.push_back({curve.Value(t), pcurve->Value(t)});
            global.push_back(-1);
            sequence.push_back(static_cast<int>(nodes.size()) - 1);
            added.push_back(sequence.back());
          }
        }
        // On a periodic face one node may close an edge at both ends of the period (u = 0
        // and u = 2 pi); the parameter plane needs the end it is at here.
        if (split && !pcurve.IsNull() &&
            nodes[node].uv.SquareDistance(pcurve->Value(polygon->Parameter(i))) > 1e-12) {
          nodes.push_back({nodes[node].p, pcurve->Value(polygon->Parameter(i))});
          global.push_back(-1);
          sequence.push_back(static_cast<int>(nodes.size()) - 1);
          continue;
        }
        sequence.push_back(node);
      }
      const int m = static_cast<int>(sequence.size());
      int previous = -1;
      for (int pos = 0; pos < m; ++pos) {
        const int node = sequence[pos];
        int* slot = nullptr;
        if (degenerated || pos == 0 || pos == m - 1) {
          const TopoDS_Vertex& v = (degenerated || pos == 0) ? first : last;
          if (!v.IsNull()) slot = &vertex_global[vertex_map.FindIndex(v)];
        }
        if (slot == nullptr)
          slot = &edge_node_global.try_emplace({edge_index, pos}, -1).first->second;
        // Reuse a vertex only if it is this node (guards against neighbours meshed apart).
        if (*slot >= 0 && !degenerated &&
            raw[*slot].Distance(nodes[node].p) > 1e-7 * std::max(scale, 1.0) + 1e-9) {
          ++mismatches;
          *slot = -1;
        }
        if (*slot < 0) {
          if (global[node] < 0) {
            raw.push_back(nodes[node].p);
            global[node] = static_cast<int>(raw.size()) - 1;
          }
          *slot = global[node];
        }
        if (global[node] < 0) global[node] = *slot;
        if (pos > 0) boundary.push_back({sequence[pos - 1], node});
        if (!degenerated && previous >= 0 && previous != *slot)
          segment_edge[undirected(previous, *slot)] = edge_index;
        previous = *slot;
      }
    }

    // Triangles: refined in the parameter plane when asked, else BRepMesh's own.
    std::vector<std::array<int, 3>> local;
    for (int t = 1; t <= tri->NbTriangles(); ++t) {
      int a = 0, b = 0, c = 0;
      tri->Triangle(t).Get(a, b, c);
      local.push_back({a - 1, b - 1, c - 1});
    }
    if (refine) {
      // The parameter plane's metric (length^2 = E du^2 + 2F du dv + G dv^2) fitted to
      // BRepMesh's triangle edges; mapping (u, v) through its Cholesky factor R makes the
      // plane roughly isometric, so the size criterion below speaks of 3D lengths.
      Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
      Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
      for (const auto& t : local) {
        for (int j = 0; j < 3; ++j) {
          const Node& p = nodes[t[j]];
          const Node& q = nodes[t[(j + 1) % 3]];
          const double du = p.uv.X() - q.uv.X(), dv = p.uv.Y() - q.uv.Y();
          const Eigen::Vector3d row(du * du, 2.0 * du * dv, dv * dv);
          normal += row * row.transpose();
          rhs += row * p.p.SquareDistance(q.p);
        }
      }
      const Eigen::Vector3d efg = normal.ldlt().solve(rhs);
      double r11 = 0.0, r12 = 0.0, r22 = 0.0;
      if (all_finite(efg) && efg[0] > 0.0 && efg[0] * efg[2] - efg[1] * efg[1] > 0.0) {
        r11 = std::sqrt(efg[0]);
        r12 = efg[1] / r11;
        r22 = std::sqrt(efg[2] - r12 * r12);
      } else {  // fall back to the derivatives at the middle
        double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
        BRepTools::UVBounds(face, u0, u1, v0, v1);
        gp_Pnt centre;
        gp_Vec du, dv;
        surface.D1(0.5 * (u0 + u1), 0.5 * (v0 + v1), centre, du, dv);
        r11 = std::max(du.Magnitude(), 1e-9);
        r22 = std::max(dv.Magnitude(), 1e-9);
      }
      const auto to_plane = [&](const gp_Pnt2d& uv) {
        return Eigen::Vector2d(r11 * uv.X() + r12 * uv.Y(), r22 * uv.Y());
      };
      const auto to_uv = [&](const Eigen::Vector2d& q) {
        const double v = q.y() / r22;
        return gp_Pnt2d((q.x() - r12 * v) / r11, v);
      };
      const auto area_3d = [&nodes](const std::vector<std::array<int, 3>>& tris) {
        double area = 0.0;
        for (const auto& t : tris) {
          area += 0.5 * gp_Vec(nodes[t[0]].p, nodes[t[1]].p)
                            .Crossed(gp_Vec(nodes[t[0]].p, nodes[t[2]].p))
                            .Magnitude();
        }
        return area;
      };
      const auto on_surface = [&](std::vector<std::array<int, 3>> triangles) {
        SurfaceTriangles face_nodes;
        face_nodes.poles = poles;
        face_nodes.period = {surface.IsUPeriodic() ? surface.UPeriod() : 0.0,
                             surface.IsVPeriodic() ? surface.VPeriod() : 0.0};
        for (const Node& node : nodes) {
          face_nodes.uv.emplace_back(node.uv.X(), node.uv.Y());
          face_nodes.points.emplace_back(node.p.X(), node.p.Y(), node.p.Z());
        }
        face_nodes.triangles = std::move(triangles);
        return face_nodes;
      };
      const auto normal_at = [&surface](const Eigen::Vector2d& uv) {
        gp_Pnt p;
        gp_Vec du, dv;
        surface.D1(uv.x(), uv.y(), p, du, dv);
        const gp_Vec n = du.Crossed(dv);
        return Eigen::Vector3d(n.X(), n.Y(), n.Z());
      };
      FaceInParameters plane;
      for (const Node& node : nodes) plane.nodes.push_back(to_plane(node.uv));
      plane.boundary = boundary;
      plane.triangles = local;
      // The longest edge the deflections allow at the sharpest curvature met on the face.
      double curvature = 0.0;
      const size_t stride = std::max<size_t>(1, nodes.size() / 25);
      for (size_t i = 0; i < nodes.size(); i += stride) {
        BRepLProp_SLProps props(surface, nodes[i].uv.X(), nodes[i].uv.Y(), 2, 1e-9);
        if (props.IsCurvatureDefined())
          curvature =
              std::max({curvature, std::abs(props.MaxCurvature()), std::abs(props.MinCurvature())});
      }
      // Never below a quarter of the limit: sliver faces and near-singular points report
      // huge curvatures, and BRepMesh's own nodes already honour the deflection there.
      double size = max_edge;
      if (curvature > 0.0) {
        size = std::min({size, std::sqrt(8.0 * refinement.deflection / curvature),
                         refinement.angle / curvature});
      }
      size = std::max(size, 0.25 * max_edge);
      // About six times the points an isometric plane would need (an equilateral triangle
      // of side `size` covers 0.43 size^2; two triangles per point).
      plane.max_added = static_cast<size_t>(3.0 * area_3d(local) / (0.43 * size * size)) + 100;
      const RefinedFace refined = refine_in_parameters(plane, size);
      bool accepted = false;
      if (refined.refined) {
        const size_t before = nodes.size();
        for (const Eigen::Vector2d& q : refined.added) {
          const gp_Pnt2d uv = to_uv(q);
          nodes.push_back({surface.Value(uv.X(), uv.Y()), uv});
        }
        // Refinement can only move the area by about the deflection; anything more means
        // the parameter plane folded somewhere (a bad pcurve): keep BRepMesh's triangles.
        const double original = area_3d(local), now = area_3d(refined.triangles);
        accepted = std::abs(now - original) <= 1e-3 * original &&
                   !turns_over(on_surface(refined.triangles), normal_at);
        // Nodes merged at one place must not be welded to two different vertices.
        for (const auto& [node, kept] : refined.merged) {
          if (global[node] >= 0 && global[kept] >= 0 && global[node] != global[kept])
            accepted = false;
        }
        if (accepted) {
          global.resize(nodes.size(), -1);
          for (const auto& [node, kept] : refined.merged) {
            if (global[kept] < 0)
              global[kept] = global[node];  // the triangles' node takes the weld
          }
          local = refined.triangles;
        } else {
          nodes.resize(before);
        }
      }
      if (!accepted) {
        // BRepMesh's triangles are fair on the surface: take in the nodes added on their
        // edges, then split their long edges on the surface.
        const auto surface_at = [&surface](const Eigen::Vector2d& uv) {
          const gp_Pnt p = surface.Value(uv.x(), uv.y());
          return Eigen::Vector3d(p.X(), p.Y(), p.Z());
        };
        SurfaceTriangles split = on_surface({});
        for (const auto& [a, b] : boundary)
          split.on_edges.insert(a < b ? std::array<int, 2>{a, b} : std::array<int, 2>{b, a});
        std::vector<std::vector<int>> rings;  // each triangle with the nodes added on its edges
        bool clipped = true;
        for (const auto& t : local) {
          std::vector<int>& ring = rings.emplace_back();
          for (int j = 0; j < 3; ++j) {
            const int a = t[j], b = t[(j + 1) % 3];
            ring.push_back(a);
            if (auto it = inserted.find(Key{a, b}); it != inserted.end()) {
              ring.insert(ring.end(), it->second.begin(), it->second.end());
            } else if (auto back = inserted.find(Key{b, a}); back != inserted.end()) {
              ring.insert(ring.end(), back->second.rbegin(), back->second.rend());
            }
          }
          if (ring.size() == 3) {
            split.triangles.push_back(t);
          } else {
            clipped = triangulate_polygon(ring, split, split.triangles) && clipped;
          }
        }
        // A sliver (a node on the opposite edge) would only multiply, and so would one that
        // splitting makes: then fan each ring around its middle and leave it at that. Where
        // splitting turns triangles over (next to an edge that lies off its surface by more
        // than their height), the rings stay as they were cut.
        SurfaceTriangles attempt = split;
        const bool fair = clipped && !has_sliver(split) &&
                          split_long_edges(attempt, size, plane.max_added, surface_at) &&
                          !has_sliver(attempt);
        if (fair && (turns_over(split, normal_at) || !turns_over(attempt, normal_at))) {
          split = std::move(attempt);
        } else {
          ++unrefined;
        }
        if (!fair) {
          split.triangles.clear();
          for (size_t r = 0; r < rings.size(); ++r) {
            const std::vector<int>& ring = rings[r];
            const std::array<int, 3>& t = local[r];
            if (ring.size() == 3) {
              split.triangles.push_back(t);
              continue;
            }
            const Eigen::Vector2d uv = (split.uv[t[0]] + split.uv[t[1]] + split.uv[t[2]]) / 3.0;
            const int centre = static_cast<int>(split.points.size());
            split.uv.push_back(uv);
            split.points.push_back(surface_at(uv));
            for (size_t j = 0; j < ring.size(); ++j)
              split.triangles.push_back({ring[j], ring[(j + 1) % ring.size()], centre});
          }
        }
        for (size_t i = nodes.size(); i < split.points.size(); ++i) {
          const Eigen::Vector3d& p = split.points[i];
          nodes.push_back(
              {gp_Pnt(p.x(), p.y(), p.z()), gp_Pnt2d(split.uv[i].x(), split.uv[i].y())});
        }
        global.resize(nodes.size(), -1);
        local = std::move(split.triangles);
      }
    }
    for (size_t i = 0; i < nodes.size(); ++i) {
      if (global[i] < 0) {
        raw.push_back(nodes[i].p);
        global[i] = static_cast<int>(raw.size()) - 1;
      }
    }
    const bool flip = face.Orientation() == TopAbs_REVERSED;
    for (const auto& t : local) {
      std::array<int, 3> v{global[t[0]], global[t[1]], global[t[2]]};
      if (flip) std::swap(v[1], v[2]);
      if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;  // collapsed at a pole or apex
      triangles.push_back(v);
      triangle_tags.push_back(tags[k]);
    }
  }
  if (mismatches > 0) {
    warnings.push_back(std::to_string(mismatches) +
                       " edge nodes of neighbouring faces did not coincide and were left unwelded");
  }
  if (unrefined > 0) {
    warnings.push_back(std::to_string(unrefined) +
                       " faces could not be refined on their surface and kept coarser triangles");
  }

  TriMesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(raw.size()), 3);
  for (size_t i = 0; i < raw.size(); ++i) {
    mesh.V.row(static_cast<Eigen::Index>(i)) << raw[i].X(), raw[i].Y(), raw[i].Z();
  }
  mesh.F.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  mesh.face_tags.resize(static_cast<Eigen::Index>(triangles.size()));
  std::map<Key, int> use;
  for (size_t t = 0; t < triangles.size(); ++t) {
    for (int j = 0; j < 3; ++j) {
      mesh.F(static_cast<Eigen::Index>(t), j) = triangles[t][j];
      ++use[undirected(triangles[t][j], triangles[t][(j + 1) % 3])];
    }
    mesh.face_tags(static_cast<Eigen::Index>(t)) = triangle_tags[t];
  }
  std::unordered_map<int, int> curve_of_edge;
  for (const auto& [segment, edge_index] : segment_edge) {
    if (use.find(segment) == use.end()) continue;  // a segment of a collapsed triangle only
    auto [slot, added] =
        curve_of_edge.try_emplace(edge_index, static_cast<int>(mesh.curves.size()));
    if (added) {
      const TopoDS_Edge& edge = TopoDS::Edge(edge_map.FindKey(edge_index));
      mesh.curves.push_back(curve_of(edge, number_of(edge)));
    }
    mesh.edge_tags.push_back({segment.first, segment.second, slot->second});
  }
  return mesh;
}

}  // namespace blankflat::cad_detail
