#pragma once
// Internal to cad/: topology queries on OpenCASCADE shapes shared by describe() and
// load_sheet().

#include <ShapeBuild_ReShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <string>
#include <vector>

namespace blankflat::cad_detail {

/// A solid, or a shell or face that belongs to no solid (compounds and assemblies are opened).
struct Body {
  TopoDS_Shape shape;
  std::string kind;  ///< solid, shell or face
};
std::vector<Body> bodies_of(const TopoDS_Shape& shape);

/// The file's faces in face-map order: position i is face index i everywhere in cad/.
TopTools_IndexedMapOfShape face_map(const TopoDS_Shape& shape);

std::string surface_name(const TopoDS_Face& face);
/// mm^2, integrated over the face's smooth pieces (split_at_creases).
double face_area(const TopoDS_Face& face);

/// Edges used by exactly one face of `shape` (seams and degenerate edges do not count).
int free_edge_count(const TopoDS_Shape& shape);

/// `shape` with each face split where its surface is not tangent-continuous (a B-spline whose
/// knot of full multiplicity is a crease or a jump in parameter speed), and each edge where its
/// curve is; `history` records what replaced what. BRepMesh meshes a face in one parameter
/// plane, and where the speed jumps (a hundred-fold on an extruded Rhino profile) its triangles
/// fold over; the smooth pieces mesh each in their own plane.
struct SmoothPieces {
  TopoDS_Shape shape;
  Handle(ShapeBuild_ReShape) history;
};
SmoothPieces split_at_creases(const TopoDS_Shape& shape);

/// The faces or edges (`kind`) of smooth.shape that a face or edge of the shape given to
/// split_at_creases became: itself when untouched. A face is replaced in steps (its edges, then
/// its pieces), so the history is followed to the end.
std::vector<TopoDS_Shape> pieces_of(const SmoothPieces& smooth, const TopoDS_Shape& original,
                                    TopAbs_ShapeEnum kind);

/// True when the face's surface folds back over itself inside the face: on a grid of samples
/// in its parameter range (those inside its trim), the normals of two neighbouring samples point
/// to opposite sides. A smooth sheet turns far less between samples a 40th of the face apart;
/// a surface whose parameter lines cross (a cusp) turns right round there.
bool surface_folds(const TopoDS_Face& face);

/// The faces as one compound (the same shapes, not copies).
TopoDS_Compound compound_of(const std::vector<TopoDS_Face>& faces);

/// Stores on every edge of a plane face the curve in the plane's parameters that OpenCASCADE
/// otherwise projects anew on every query (files seldom carry them for planes). Each query of a
/// face's parameter bounds, as every BRepAdaptor_Surface of it and every point classification
/// makes, projects all the face's edges: on a panel of a hundred holes, that was a third of the
/// time from file to mesh. The curves are the projections the queries made, so nothing else
/// changes.
void store_plane_pcurves(const TopoDS_Shape& shape);

/// Fills the triangulations of `shape` with BRepMesh (old ones are dropped first).
void mesh_shape(const TopoDS_Shape& shape, double deflection, double angle);

/// Meshes `shape` as coarsely as formed_features() measures an island (how far its nodes stand
/// out of its base): chords within 1/1000 of `size` (the solid's box diagonal, mm) and 0.5 rad
/// between neighbouring normals.
void mesh_for_analysis(const TopoDS_Shape& shape, double size);

}  // namespace blankflat::cad_detail
