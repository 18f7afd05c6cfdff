#include "cad/describe.hpp"

#include <BRepAdaptor_Curve.hxx>
#include <BRepBndLib.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepTools.hxx>
#include <BRepTools_WireExplorer.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <GCPnts_AbscissaPoint.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Wire.hxx>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "occt_read.hpp"
#include "occt_shapes.hpp"
#include "occt_sheet_solid.hpp"

namespace blankflat {

namespace fs = std::filesystem;
using namespace cad_detail;

namespace {

const char* curve_name(const BRepAdaptor_Curve& curve) {
  switch (curve.GetType()) {
    case GeomAbs_Line:
      return "line";
    case GeomAbs_Circle:
      return "circle";
    default:
      return "other";
  }
}

std::vector<CadEdgeInfo> edge_list(const TopTools_IndexedMapOfShape& edges,
                                   const TopTools_IndexedMapOfShape& faces,
                                   const TopoDS_Shape& shape) {
  TopTools_IndexedDataMapOfShapeListOfShape edge_faces;
  TopExp::MapShapesAndUniqueAncestors(shape, TopAbs_EDGE, TopAbs_FACE, edge_faces);
  std::vector<CadEdgeInfo> out;
  for (int i = 1; i <= edges.Extent(); ++i) {
    const TopoDS_Edge& edge = TopoDS::Edge(edges(i));
    CadEdgeInfo& e = out.emplace_back();
    e.index = i - 1;
    e.degenerate = BRep_Tool::Degenerated(edge);
    e.curve = "other";
    if (!e.degenerate) {
      const BRepAdaptor_Curve curve(edge);
      e.curve = curve_name(curve);
      e.length = GCPnts_AbscissaPoint::Length(curve);
    }
    const int at = edge_faces.FindIndex(edge);  // 0 for an edge of no face (a loose wire)
    if (at > 0) {
      for (const TopoDS_Shape& face : edge_faces.FindFromIndex(at))
        e.faces.push_back(faces.FindIndex(face) - 1);
    }
    e.seam = e.faces.size() == 1 &&
             BRep_Tool::IsClosed(edge, TopoDS::Face(edge_faces.FindFromIndex(at).First()));
    e.free = e.faces.size() == 1 && !e.seam && !e.degenerate;
  }
  return out;
}

// Roles of the faces of sheet-metal solid `sheet`, whose own faces are `own`.
void set_roles(const SheetSolid& sheet, const TopTools_IndexedMapOfShape& own,
               const TopTools_IndexedMapOfShape& faces, std::vector<CadFaceInfo>& info) {
  TopTools_IndexedMapOfShape hole_edges;  // edges of the side faces' inner wires
  for (const std::vector<TopoDS_Face>* side : {&sheet.side_a, &sheet.side_b}) {
    for (const TopoDS_Face& face : *side) {
      const TopoDS_Wire outer = BRepTools::OuterWire(face);
      for (TopExp_Explorer ex(face, TopAbs_WIRE); ex.More(); ex.Next()) {
        if (!ex.Current().IsSame(outer)) TopExp::MapShapes(ex.Current(), TopAbs_EDGE, hole_edges);
      }
    }
  }
  for (int i = 1; i <= own.Extent(); ++i) {
    CadFaceInfo& f = info[static_cast<size_t>(faces.FindIndex(own(i)) - 1)];
    f.role = "edge face";
    for (TopExp_Explorer ex(own(i), TopAbs_EDGE); ex.More(); ex.Next()) {
      if (hole_edges.Contains(ex.Current())) f.role = "hole wall";
    }
  }
  for (const bool b : {false, true}) {
    const std::vector<TopoDS_Face>& side = b ? sheet.side_b : sheet.side_a;
    const FormedFeatures formed = formed_features(sheet, side);
    for (const TopoDS_Face& face : side) {
      CadFaceInfo& f = info[static_cast<size_t>(faces.FindIndex(face) - 1)];
      f.side = b ? "B" : "A";
      const bool is_formed = std::any_of(formed.faces.begin(), formed.faces.end(),
                                         [&](const TopoDS_Face& g) { return g.IsSame(face); });
      const std::optional<double> radius =
          is_formed ? std::nullopt : bend_inner_radius(face, sheet.thickness);
      f.role = is_formed ? "formed" : radius ? "bend" : std::string("side ") + f.side;
      f.radius_mm = radius.value_or(0.0);
    }
  }
}

}  // namespace

CadInfo describe(const fs::path& path, bool verbose) {
  OcctSession session(verbose);
  ReadShape read = read_shape(path);
  CadInfo info;
  info.file = path;
  info.format = read.format == CadFormat::step ? "STEP" : "IGES";
  info.schema = read.schema;
  info.file_unit = read.file_unit;
  info.roots = read.roots;
  info.failed_roots = read.failed_roots;
  info.warnings = read.warnings;

  guarded(path, "describing the part", [&] {
    const TopoDS_Shape& shape = read.shape;
    const TopTools_IndexedMapOfShape faces = face_map(shape);
    TopTools_IndexedMapOfShape edges;
    TopExp::MapShapes(shape, TopAbs_EDGE, edges);
    info.free_edges = free_edge_count(shape);
    info.edges = edge_list(edges, faces, shape);
    Bnd_Box box;
    BRepBndLib::AddOptimal(shape, box, false, false);
    // Degenerate edges of some exports carry curves that run off to 1e100; the box of the
    // B-rep vertices is then the honest size of the part (it may miss a face's bulge).
    Bnd_Box vertex_box;
    for (TopExp_Explorer it(shape, TopAbs_VERTEX); it.More(); it.Next()) {
      vertex_box.Add(BRep_Tool::Pnt(TopoDS::Vertex(it.Current())));
    }
    if (!box.IsVoid() && !vertex_box.IsVoid() &&
        std::sqrt(box.SquareExtent()) > 1e3 * std::max(std::sqrt(vertex_box.SquareExtent()), 1.0)) {
      box = vertex_box;
      info.warnings.push_back(
          "the geometry's bounding box runs off to infinity (degenerate curves); the size "
          "shown is that of the part's vertices");
    }
    if (!box.IsVoid()) {
      double x0, y0, z0, x1, y1, z1;
      box.Get(x0, y0, z0, x1, y1, z1);
      info.bbox_min = {x0, y0, z0};
      info.bbox_max = {x1, y1, z1};
    }

    info.faces.resize(static_cast<size_t>(faces.Extent()));
    for (int i = 1; i <= faces.Extent(); ++i) {
      const TopoDS_Face& face = TopoDS::Face(faces.FindKey(i));
      CadFaceInfo& f = info.faces[static_cast<size_t>(i - 1)];
      f.index = i - 1;
      f.surface = surface_name(face);
      f.area = face_area(face);
      const TopoDS_Wire outer = BRepTools::OuterWire(face);
      for (TopExp_Explorer ex(face, TopAbs_WIRE); ex.More(); ex.Next()) {
        if (ex.Current().IsSame(outer)) continue;
        std::vector<int>& hole = f.hole_edges.emplace_back();
        for (BRepTools_WireExplorer edge(TopoDS::Wire(ex.Current()), face); edge.More();
             edge.Next()) {
          hole.push_back(edges.FindIndex(edge.Current()) - 1);
        }
        // A wire whose edges do not connect (an invalid face) is listed as stored.
        TopTools_IndexedMapOfShape stored;
        TopExp::MapShapes(ex.Current(), TopAbs_EDGE, stored);
        if (static_cast<int>(hole.size()) < stored.Extent()) {
          hole.clear();
          for (int k = 1; k <= stored.Extent(); ++k) hole.push_back(edges.FindIndex(stored(k)) - 1);
        }
      }
      f.holes = static_cast<int>(f.hole_edges.size());
      f.valid = BRepCheck_Analyzer(face).IsValid();
      f.role = "surface";  // unless a solid below claims it
    }
    const std::vector<Body> bodies = bodies_of(shape);
    for (size_t b = 0; b < bodies.size(); ++b) {
      CadBodyInfo body;
      body.index = static_cast<int>(b);
      body.kind = bodies[b].kind;
      for (TopExp_Explorer ex(bodies[b].shape, TopAbs_SHELL); ex.More(); ex.Next()) ++body.shells;
      TopTools_IndexedMapOfShape own;
      TopExp::MapShapes(bodies[b].shape, TopAbs_FACE, own);
      body.faces = own.Extent();
      for (int i = 1; i <= own.Extent(); ++i) {
        CadFaceInfo& f = info.faces[static_cast<size_t>(faces.FindIndex(own(i)) - 1)];
        if (f.body == 0 && b > 0 && f.index >= 0) f.body = static_cast<int>(b);
        body.area += f.area;
      }
      body.free_edges = free_edge_count(bodies[b].shape);
      body.closed = body.free_edges == 0;
      const int product = read.products.find(bodies[b].shape).first;
      if (product >= 0) {
        body.product = read.products.products[static_cast<size_t>(product)].name;
        body.material = read.products.products[static_cast<size_t>(product)].material;
      }
      for (size_t earlier = 0; earlier < b && body.instance_of < 0; ++earlier) {
        if (bodies[earlier].shape.TShape() == bodies[b].shape.TShape())
          body.instance_of = info.bodies[earlier].instance_of >= 0
                                 ? info.bodies[earlier].instance_of
                                 : static_cast<int>(earlier);
      }
      if (body.kind == "solid") {
        const SheetSolid sheet = analyse_sheet_solid(bodies[b].shape);
        body.sheet = sheet.sheet;
        body.thickness = sheet.sheet ? sheet.thickness : 0.0;
        body.note = sheet.sheet ? "sheet-metal solid" : "not a sheet: " + sheet.note;
        if (sheet.sheet) {
          set_roles(sheet, own, faces, info.faces);
        } else {
          for (int i = 1; i <= own.Extent(); ++i) {
            info.faces[static_cast<size_t>(faces.FindIndex(own(i)) - 1)].role = "not a sheet";
          }
        }
      } else if (body.closed) {
        body.note = "closed skin: it has no boundary, so it cannot be developed without a cut";
      }
      info.bodies.push_back(body);
    }
  });
  return info;
}

void to_json(nlohmann::json& json, const CadInfo& info) {
  json = nlohmann::json{{"file", info.file.string()},
                        {"format", info.format},
                        {"schema", info.schema},
                        {"file_unit", info.file_unit},
                        {"roots", info.roots},
                        {"failed_roots", info.failed_roots},
                        {"free_edges", info.free_edges},
                        {"bbox_min", info.bbox_min},
                        {"bbox_max", info.bbox_max},
                        {"warnings", info.warnings},
                        {"bodies", nlohmann::json::array()},
                        {"faces", nlohmann::json::array()},
                        {"edges", nlohmann::json::array()}};
  for (const CadBodyInfo& b : info.bodies) {
    json["bodies"].push_back({{"index", b.index},
                              {"kind", b.kind},
                              {"shells", b.shells},
                              {"faces", b.faces},
                              {"free_edges", b.free_edges},
                              {"closed", b.closed},
                              {"area", b.area},
                              {"sheet", b.sheet},
                              {"thickness", b.thickness},
                              {"note", b.note},
                              {"product", b.product},
                              {"material", b.material},
                              {"instance_of", b.instance_of}});
  }
  for (const CadFaceInfo& f : info.faces) {
    json["faces"].push_back({{"index", f.index},
                             {"body", f.body},
                             {"surface", f.surface},
                             {"area", f.area},
                             {"holes", f.holes},
                             {"hole_edges", f.hole_edges},
                             {"valid", f.valid},
                             {"role", f.role},
                             {"radius_mm", f.radius_mm},
                             {"side", f.side}});
  }
  for (const CadEdgeInfo& e : info.edges) {
    json["edges"].push_back({{"index", e.index},
                             {"curve", e.curve},
                             {"length", e.length},
                             {"faces", e.faces},
                             {"free", e.free},
                             {"seam", e.seam},
                             {"degenerate", e.degenerate}});
  }
}

void from_json(const nlohmann::json& json, CadInfo& info) {
  info = CadInfo{};
  info.file = json.at("file").get<std::string>();
  json.at("format").get_to(info.format);
  json.at("schema").get_to(info.schema);
  json.at("file_unit").get_to(info.file_unit);
  json.at("roots").get_to(info.roots);
  json.at("failed_roots").get_to(info.failed_roots);
  json.at("free_edges").get_to(info.free_edges);
  json.at("bbox_min").get_to(info.bbox_min);
  json.at("bbox_max").get_to(info.bbox_max);
  json.at("warnings").get_to(info.warnings);
  for (const nlohmann::json& b : json.at("bodies")) {
    CadBodyInfo& body = info.bodies.emplace_back();
    b.at("index").get_to(body.index);
    b.at("kind").get_to(body.kind);
    b.at("shells").get_to(body.shells);
    b.at("faces").get_to(body.faces);
    b.at("free_edges").get_to(body.free_edges);
    b.at("closed").get_to(body.closed);
    b.at("area").get_to(body.area);
    b.at("sheet").get_to(body.sheet);
    b.at("thickness").get_to(body.thickness);
    b.at("note").get_to(body.note);
    b.at("product").get_to(body.product);
    b.at("material").get_to(body.material);
    b.at("instance_of").get_to(body.instance_of);
  }
  for (const nlohmann::json& f : json.at("faces")) {
    CadFaceInfo& face = info.faces.emplace_back();
    f.at("index").get_to(face.index);
    f.at("body").get_to(face.body);
    f.at("surface").get_to(face.surface);
    f.at("area").get_to(face.area);
    f.at("holes").get_to(face.holes);
    f.at("hole_edges").get_to(face.hole_edges);
    f.at("valid").get_to(face.valid);
    f.at("role").get_to(face.role);
    f.at("radius_mm").get_to(face.radius_mm);
    f.at("side").get_to(face.side);
  }
  for (const nlohmann::json& e : json.at("edges")) {
    CadEdgeInfo& edge = info.edges.emplace_back();
    e.at("index").get_to(edge.index);
    e.at("curve").get_to(edge.curve);
    e.at("length").get_to(edge.length);
    e.at("faces").get_to(edge.faces);
    e.at("free").get_to(edge.free);
    e.at("seam").get_to(edge.seam);
    e.at("degenerate").get_to(edge.degenerate);
  }
}

}  // namespace blankflat
