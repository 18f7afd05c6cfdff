#pragma once
// Internal to cad/: clean-up steps on the welded sheet mesh (plain data, no OpenCASCADE).

#include "mesh/trimesh.hpp"

namespace blankflat::cad_detail {

/// Makes the triangles of every edge-connected component agree in orientation, keeping per
/// component the orientation of the larger area as it came from CAD. Returns how many
/// triangles were flipped; *orientable is false when some component is not orientable.
int orient_consistently(TriMesh& mesh, bool* orientable);

/// Drops vertices no triangle uses, renumbering triangles and edge tags.
void remove_unused_vertices(TriMesh& mesh);

/// Appends `part` to `mesh` (vertex and curve indices shifted).
void append(TriMesh& mesh, const TriMesh& part);

}  // namespace blankflat::cad_detail
