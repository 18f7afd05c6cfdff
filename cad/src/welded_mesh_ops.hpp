#pragma once
// Internal to cad/: clean-up steps on the welded sheet mesh (plain data, no OpenCASCADE).

#include <vector>

#include "core/trimesh.hpp"

namespace blankflat::cad_detail {

/// A sharp bend of the meshed side of a sheet solid: the edge between the faces tagged face_a
/// and face_b, which develops to `width` across (theta K t for an inner radius of 0).
struct CreaseStrip {
  int face_a = -1, face_b = -1;
  int strip_face = -1;  ///< the tag its strip gets: the bend's face on the other side
  double width = 0.0;   ///< mm
};

/// Opens every crease found in the mesh: its vertices are split, the two copies moved a little
/// apart into their own faces (by at most 5 % of `thickness` and a quarter of the triangles
/// beside it, so none turns over), and a strip of triangles between them gets a stretch chart
/// of the crease's width plus what the two faces lost. Returns how many were found.
int open_creases(TriMesh& mesh, const std::vector<CreaseStrip>& creases, double thickness);

/// Interior vertices whose triangles' corner angles add up to more than 0.5 rad away from
/// 2 pi: a tessellation folded over itself, or a cone's apex. No smooth sheet meshed at the
/// deflections' chord lengths comes near that (its defect is its Gaussian curvature times
/// the area around the vertex). Vertices on a formed feature's faces (charts of stiffness
/// below 1), which curve both ways, are left out.
int strongly_curved_vertices(const TriMesh& mesh);

/// True when the rest shapes of the mesh's triangles (rest_triangles) fit together flat: laid into
/// the plane one from the next across their edges, every vertex comes to one place (within 1e-7
/// of the mesh's size). The blank is then exact however coarse the triangles; otherwise its
/// strain spreads over them, and their size matters. False where neighbours disagree on their
/// orientation.
bool rests_flat(const TriMesh& mesh);

/// True when a boundary vertex lies within `tolerance` of a boundary edge it is not on: pieces
/// that the weld left apart and the sheet's preparation will stitch (faces whose edges do not
/// match, a T-junction), so the mesh as it stands says nothing of the stitched one's fit.
bool boundaries_touch(const TriMesh& mesh, double tolerance);

}  // namespace blankflat::cad_detail
