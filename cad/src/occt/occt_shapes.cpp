#include "occt_shapes.hpp"

#include <BRepAdaptor_Surface.hxx>
#include <BRepGProp.hxx>
#include <BRepLib.hxx>
#include <BRepMesh_Context.hxx>
#include <BRepMesh_DelabellaMeshAlgoFactory.hxx>
#include <BRepMesh_FaceDiscret.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepMesh_MeshAlgoFactory.hxx>
#include <BRepTools.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <GProp_GProps.hxx>
#include <IMeshTools_Parameters.hxx>
#include <ShapeUpgrade_ShapeDivideContinuity.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <functional>
#include <optional>

namespace blankflat::cad_detail {

std::vector<Body> bodies_of(const TopoDS_Shape& shape) {
  std::vector<Body> bodies;
  TopTools_IndexedMapOfShape seen;
  const auto add = [&](const TopoDS_Shape& s, const char* kind) {
    if (seen.Add(s) > static_cast<int>(bodies.size())) bodies.push_back({s, kind});
  };
  for (TopExp_Explorer ex(shape, TopAbs_SOLID); ex.More(); ex.Next()) add(ex.Current(), "solid");
  for (TopExp_Explorer ex(shape, TopAbs_SHELL, TopAbs_SOLID); ex.More(); ex.Next())
    add(ex.Current(), "shell");
  for (TopExp_Explorer ex(shape, TopAbs_FACE, TopAbs_SHELL); ex.More(); ex.Next())
    add(ex.Current(), "face");
  return bodies;
}

TopTools_IndexedMapOfShape face_map(const TopoDS_Shape& shape) {
  TopTools_IndexedMapOfShape faces;
  TopExp::MapShapes(shape, TopAbs_FACE, faces);
  return faces;
}

std::string surface_name(const TopoDS_Face& face) {
  switch (BRepAdaptor_Surface(face, false).GetType()) {
    case GeomAbs_Plane:
      return "plane";
    case GeomAbs_Cylinder:
      return "cylinder";
    case GeomAbs_Cone:
      return "cone";
    case GeomAbs_Sphere:
      return "sphere";
    case GeomAbs_Torus:
      return "torus";
    case GeomAbs_BezierSurface:
      return "bezier";
    case GeomAbs_BSplineSurface:
      return "bspline";
    case GeomAbs_SurfaceOfRevolution:
      return "revolution";
    case GeomAbs_SurfaceOfExtrusion:
      return "extrusion";
    case GeomAbs_OffsetSurface:
      return "offset";
    default:
      return "other";
  }
}

double face_area(const TopoDS_Face& face) {
  // Integrated piece by piece: one Gauss rule over a parameter speed that jumps at a crease
  // misses (0.3 % on the vz387 panel). An elementary surface has no crease, and its
  // boundary's pcurves are integrated span by span anyway, so it needs no split (which cost a
  // threaded screw's analysis a fifth of its time).
  const GeomAbs_SurfaceType type = BRepAdaptor_Surface(face, false).GetType();
  if (type == GeomAbs_Plane || type == GeomAbs_Cylinder || type == GeomAbs_Cone ||
      type == GeomAbs_Sphere || type == GeomAbs_Torus) {
    GProp_GProps props;
    BRepGProp::SurfaceProperties(face, props);
    return std::abs(props.Mass());
  }
  double area = 0.0;
  for (TopExp_Explorer ex(split_at_creases(face).shape, TopAbs_FACE); ex.More(); ex.Next()) {
    GProp_GProps props;
    BRepGProp::SurfaceProperties(ex.Current(), props);
    area += std::abs(props.Mass());
  }
  return area;
}

int free_edge_count(const TopoDS_Shape& shape) {
  TopTools_IndexedDataMapOfShapeListOfShape edge_faces;
  TopExp::MapShapesAndUniqueAncestors(shape, TopAbs_EDGE, TopAbs_FACE, edge_faces);
  int count = 0;
  for (int i = 1; i <= edge_faces.Extent(); ++i) {
    const TopoDS_Edge& edge = TopoDS::Edge(edge_faces.FindKey(i));
    const TopTools_ListOfShape& faces = edge_faces.FindFromIndex(i);
    if (BRep_Tool::Degenerated(edge) || faces.Extent() != 1) continue;
    if (BRep_Tool::IsClosed(edge, TopoDS::Face(faces.First()))) continue;  // a seam
    ++count;
  }
  return count;
}

SmoothPieces split_at_creases(const TopoDS_Shape& shape) {
  ShapeUpgrade_ShapeDivideContinuity divide(shape);
  divide.SetBoundaryCriterion(GeomAbs_C1);
  divide.SetPCurveCriterion(GeomAbs_C1);
  divide.SetSurfaceCriterion(GeomAbs_C1);
  divide.Perform();
  return {divide.Result(), divide.GetContext()};
}

std::vector<TopoDS_Shape> pieces_of(const SmoothPieces& smooth, const TopoDS_Shape& original,
                                    TopAbs_ShapeEnum kind) {
  std::vector<TopoDS_Shape> pieces;
  const std::function<void(const TopoDS_Shape&, int)> follow = [&](const TopoDS_Shape& shape,
                                                                   int depth) {
    const TopoDS_Shape now = smooth.history->Value(shape);
    if (now.IsNull()) return;  // removed
    if (now.IsSame(shape) || depth > 32) {
      pieces.push_back(now);
      return;
    }
    for (TopExp_Explorer ex(now, kind); ex.More(); ex.Next()) follow(ex.Current(), depth + 1);
  };
  follow(original, 0);
  return pieces;
}

bool surface_folds(const TopoDS_Face& face) {
  constexpr int n = 40;
  const BRepAdaptor_Surface surface(face, false);
  BRepTopAdaptor_FClass2d inside(face, 1e-9);
  double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
  BRepTools::UVBounds(face, u0, u1, v0, v1);
  std::vector<std::optional<gp_Dir>> normals((n + 1) * (n + 1));
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const double u = u0 + (u1 - u0) * i / n, v = v0 + (v1 - v0) * j / n;
      if (inside.Perform(gp_Pnt2d(u, v)) != TopAbs_IN) continue;
      gp_Pnt p;
      gp_Vec du, dv;
      surface.D1(u, v, p, du, dv);
      const gp_Vec normal = du.Crossed(dv);
      if (normal.Magnitude() > 1e-12 * std::max(du.SquareMagnitude(), dv.SquareMagnitude()))
        normals[i * (n + 1) + j] = gp_Dir(normal);
    }
  }
  const auto opposite = [&](int a, int b) {
    return normals[a] && normals[b] && normals[a]->Dot(*normals[b]) < 0.0;
  };
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const int a = i * (n + 1) + j;
      if ((i < n && opposite(a, a + n + 1)) || (j < n && opposite(a, a + 1))) return true;
    }
  }
  return false;
}

TopoDS_Compound compound_of(const std::vector<TopoDS_Face>& faces) {
  TopoDS_Compound compound;
  BRep_Builder builder;
  builder.MakeCompound(compound);
  for (const TopoDS_Face& face : faces) builder.Add(compound, face);
  return compound;
}

void store_plane_pcurves(const TopoDS_Shape& shape) {
  TopTools_IndexedMapOfShape faces;
  TopExp::MapShapes(shape, TopAbs_FACE, faces);
  for (int i = 1; i <= faces.Extent(); ++i) {
    const TopoDS_Face& face = TopoDS::Face(faces.FindKey(i));
    if (BRepAdaptor_Surface(face, false).GetType() != GeomAbs_Plane) continue;
    TopTools_ListOfShape edges;
    for (TopExp_Explorer ex(face, TopAbs_EDGE); ex.More(); ex.Next()) edges.Append(ex.Current());
    BRepLib::BuildPCurveForEdgesOnPlane(edges, face);  // stores only those it had to project
  }
}

namespace {

// Planes by Delabella's Delaunay triangulation, every other surface by BRepMesh's own. On a
// plane both only triangulate the edges' nodes (no point is added inside), and Delabella does
// so some three times faster where a face has many holes; weld_faces re-triangulates plane faces
// from their nodes anyway. On curved faces the classic algorithm places the inner nodes, and
// the blank of a freeform face follows them.
class PlanesByDelabella : public IMeshTools_MeshAlgoFactory {
 public:
  Handle(IMeshTools_MeshAlgo)
      GetAlgo(GeomAbs_SurfaceType type, const IMeshTools_Parameters& parameters) const override {
    return type == GeomAbs_Plane ? planes_->GetAlgo(type, parameters)
                                 : others_->GetAlgo(type, parameters);
  }

 private:
  Handle(IMeshTools_MeshAlgoFactory) planes_ = new BRepMesh_DelabellaMeshAlgoFactory();
  Handle(IMeshTools_MeshAlgoFactory) others_ = new BRepMesh_MeshAlgoFactory();
};

}  // namespace

void mesh_shape(const TopoDS_Shape& shape, double deflection, double angle) {
  BRepTools::Clean(shape);
  IMeshTools_Parameters params;
  params.Deflection = deflection;
  params.Angle = angle;
  params.Relative = false;
  params.InParallel = false;  // deterministic, and kind to machines shared by batch workers
  Handle(IMeshTools_Context) context = new BRepMesh_Context();
  context->SetFaceDiscret(new BRepMesh_FaceDiscret(new PlanesByDelabella()));
  BRepMesh_IncrementalMesh mesher;
  mesher.SetShape(shape);
  mesher.ChangeParameters() = params;
  mesher.Perform(context);
}

void mesh_for_analysis(const TopoDS_Shape& shape, double size) {
  mesh_shape(shape, 1e-3 * size, 0.5);
}

}  // namespace blankflat::cad_detail
