#pragma once
// Internal to cad/: one TriMesh from the triangulations of a set of faces, welded exactly
// along the edges they share.

#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <functional>
#include <string>
#include <vector>

#include "core/trimesh.hpp"

namespace blankflat::cad_detail {

/// Welds the triangulations of `faces` (already meshed) into one mesh: nodes of a shared
/// edge's polygon on triangulation become one vertex per polygon position, nodes on a CAD
/// vertex one vertex, so faces meet exactly without any distance tolerance. Reversed faces
/// get their triangles flipped. Triangles carry tags[i]; mesh edges lying on a CAD edge, on
/// the boundary or inside (where the sheet may be cut open), carry that edge with its
/// line/circle kind and the number `number_of` gives it (CadCurve::cad_edge).
/// With max_edge > 0, edge polygons are first subdivided (at curve parameters, identically
/// for every face on the edge) and each face is re-triangulated in its parameter plane with
/// interior points so that no triangle edge is much longer than max_edge, nor than the
/// chord that the deflections allow at the face's sharpest curvature; without `interior`, the
/// edges' nodes are taken in with no point added inside.
/// Faces with no triangulation are skipped; *skipped gets their positions in `faces`.
struct Refinement {
  double max_edge = 0.0;    ///< mm; 0 keeps BRepMesh's triangles
  double deflection = 0.0;  ///< chordal deflection, mm
  double angle = 0.0;       ///< angular deflection, rad
  bool interior = true;     ///< add interior points (with max_edge > 0)
};
using EdgeNumber = std::function<int(const TopoDS_Edge&)>;
TriMesh weld_faces(const std::vector<TopoDS_Face>& faces, const std::vector<int>& tags,
                   const EdgeNumber& number_of, const Refinement& refinement,
                   std::vector<int>* skipped, std::vector<std::string>& warnings);

}  // namespace blankflat::cad_detail
