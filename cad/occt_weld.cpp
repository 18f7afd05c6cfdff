#include "cad/occt_weld.hpp"

#include <BRepAdaptor_Curve.hxx>
#include <BRep_Tool.hxx>
#include <Poly_PolygonOnTriangulation.hxx>
#include <Poly_Triangulation.hxx>
#include <TColStd_HArray1OfReal.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Vertex.hxx>
#include <gp_Circ.hxx>

#include <map>
#include <unordered_map>

namespace blankflat::cad_detail {

namespace {

using Key = std::pair<int, int>;
Key undirected(int a, int b) { return a < b ? Key{a, b} : Key{b, a}; }

CadCurve curve_of(const TopoDS_Edge& edge, int index) {
  CadCurve curve;
  curve.cad_edge = index;
  BRepAdaptor_Curve adaptor(edge);
  switch (adaptor.GetType()) {
    case GeomAbs_Line: curve.kind = CurveKind::line; break;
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
    default: curve.kind = CurveKind::other; break;
  }
  return curve;
}

}  // namespace

TriMesh weld_faces(const std::vector<TopoDS_Face>& faces, const std::vector<int>& tags,
                   const NodeMap* node_map, int* skipped, std::vector<std::string>& warnings) {
  TopTools_IndexedMapOfShape edge_map, vertex_map;
  for (const TopoDS_Face& face : faces) {
    TopExp::MapShapes(face, TopAbs_EDGE, edge_map);
    TopExp::MapShapes(face, TopAbs_VERTEX, vertex_map);
  }
  std::vector<gp_Pnt> raw;              // node positions on the CAD surface
  std::vector<std::vector<NodeUse>> uses;  // per vertex, when node_map is given
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> triangle_tags;
  std::vector<int> vertex_global(vertex_map.Extent() + 1, -1);
  std::map<Key, int> edge_node_global;  // (CAD edge, position along its polygon) -> vertex
  std::map<Key, int> segment_edge;      // mesh edge on a CAD edge -> that edge's index
  int mismatches = 0;
  if (skipped != nullptr) *skipped = 0;

  double scale = 0.0;  // a length of the part, for the weld check below
  for (size_t k = 0; k < faces.size(); ++k) {
    const TopoDS_Face& face = faces[k];
    TopLoc_Location location;
    const Handle(Poly_Triangulation)& tri = BRep_Tool::Triangulation(face, location);
    if (tri.IsNull() || tri->NbTriangles() == 0) {
      if (skipped != nullptr) ++*skipped;
      continue;
    }
    const gp_Trsf trsf = location.Transformation();
    const auto node_point = [&](int node) { return tri->Node(node).Transformed(trsf); };
    if (scale == 0.0 && tri->NbNodes() > 1) scale = node_point(1).Distance(node_point(tri->NbNodes()));
    std::vector<int> local(tri->NbNodes() + 1, -1);
    const bool has_uv = tri->HasUVNodes();
    const auto new_vertex = [&](int node) {
      raw.push_back(node_point(node));
      if (node_map != nullptr) uses.emplace_back();
      return static_cast<int>(raw.size()) - 1;
    };
    const auto note_use = [&](int vertex, int node) {
      if (node_map == nullptr || !has_uv) return;
      auto& list = uses[static_cast<size_t>(vertex)];
      if (list.empty() || list.back().face != &face) list.push_back({&face, tri->UVNode(node)});
    };
    // An existing vertex is reused only if it really is this node (guards against two
    // faces meshed with different edge discretisations).
    const auto same_point = [&](int vertex, int node) {
      return raw[vertex].Distance(node_point(node)) <= 1e-7 * std::max(scale, 1.0) + 1e-9;
    };

    for (TopExp_Explorer ex(face, TopAbs_EDGE); ex.More(); ex.Next()) {
      const TopoDS_Edge& edge = TopoDS::Edge(ex.Current());
      const Handle(Poly_PolygonOnTriangulation)& polygon = BRep_Tool::PolygonOnTriangulation(edge, tri, location);
      if (polygon.IsNull()) continue;
      const int edge_index = edge_map.FindIndex(edge);
      const int n = polygon->NbNodes();
      TopoDS_Vertex first, last;  // in the edge's own parameter sense
      TopExp::Vertices(edge, first, last);
      const bool degenerated = BRep_Tool::Degenerated(edge);
      // Polygon order is normally the edge's parameter order; trust the geometry.
      bool backwards = false;
      if (!first.IsNull() && !last.IsNull() && !first.IsSame(last)) {
        const gp_Pnt start = node_point(polygon->Node(1));
        backwards = start.Distance(BRep_Tool::Pnt(last)) < start.Distance(BRep_Tool::Pnt(first));
      } else if (polygon->HasParameters()) {
        backwards = polygon->Parameter(1) > polygon->Parameter(n);
      }
      int previous = -1;
      for (int i = 1; i <= n; ++i) {
        const int node = polygon->Node(i);
        const int position = backwards ? n - i : i - 1;
        int* slot = nullptr;
        if (degenerated || position == 0 || position == n - 1) {
          const TopoDS_Vertex& v = (degenerated || position == 0) ? first : last;
          if (!v.IsNull()) slot = &vertex_global[vertex_map.FindIndex(v)];
        }
        if (slot == nullptr) slot = &edge_node_global.try_emplace({edge_index, position}, -1).first->second;
        if (*slot >= 0 && !degenerated && !same_point(*slot, node)) {
          ++mismatches;
          *slot = -1;
        }
        if (*slot < 0) *slot = local[node] >= 0 ? local[node] : new_vertex(node);
        const int vertex = *slot;
        if (local[node] < 0) {
          local[node] = vertex;
          note_use(vertex, node);
        }
        if (!degenerated && previous >= 0 && previous != vertex) segment_edge[undirected(previous, vertex)] = edge_index;
        previous = vertex;
      }
    }
    for (int node = 1; node <= tri->NbNodes(); ++node) {
      if (local[node] < 0) {
        local[node] = new_vertex(node);
        note_use(local[node], node);
      }
    }
    const bool flip = face.Orientation() == TopAbs_REVERSED;
    for (int t = 1; t <= tri->NbTriangles(); ++t) {
      int a = 0, b = 0, c = 0;
      tri->Triangle(t).Get(a, b, c);
      if (flip) std::swap(b, c);
      const std::array<int, 3> v{local[a], local[b], local[c]};
      if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;  // collapsed at a pole or apex
      triangles.push_back(v);
      triangle_tags.push_back(tags[k]);
    }
  }
  if (mismatches > 0) {
    warnings.push_back(std::to_string(mismatches) +
                       " edge nodes of neighbouring faces did not coincide and were left unwelded");
  }

  TriMesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(raw.size()), 3);
  for (size_t i = 0; i < raw.size(); ++i) {
    const gp_Pnt p = node_map != nullptr && !uses[i].empty() ? (*node_map)(uses[i], raw[i]) : raw[i];
    mesh.V.row(static_cast<Eigen::Index>(i)) << p.X(), p.Y(), p.Z();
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
    const auto it = use.find(segment);
    if (it == use.end() || it->second != 1) continue;
    auto [slot, added] = curve_of_edge.try_emplace(edge_index, static_cast<int>(mesh.curves.size()));
    if (added) mesh.curves.push_back(curve_of(TopoDS::Edge(edge_map.FindKey(edge_index)), edge_index));
    mesh.edge_tags.push_back({segment.first, segment.second, slot->second});
  }
  return mesh;
}

}  // namespace blankflat::cad_detail
