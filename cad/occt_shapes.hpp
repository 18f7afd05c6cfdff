#pragma once
// Internal to cad/: topology queries on OpenCASCADE shapes shared by describe() and
// load_sheet().

#include <TopTools_IndexedMapOfShape.hxx>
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
double face_area(const TopoDS_Face& face);

/// Edges used by exactly one face of `shape` (seams and degenerate edges do not count).
int free_edge_count(const TopoDS_Shape& shape);

/// Fills the triangulations of `shape` with BRepMesh (old ones are dropped first).
void mesh_shape(const TopoDS_Shape& shape, double deflection, double angle);

}  // namespace blankflat::cad_detail
