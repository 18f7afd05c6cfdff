#pragma once
// The layouts the release starts from: the paper's initial planar graph (initial_graph.cpp)
// and Tutte's embedding as the fallback (convex_layout.cpp), with their shared helpers.

#include <utility>

#include "element_mesh.hpp"
#include "numerics/spd_solver.hpp"
#include "patterns.hpp"

namespace blankflat::flatten_detail {

/// The well-separated pair: the vertex farthest from the centroid, and the one farthest from
/// it. Both depend on the 3D shape only, so a moved or rotated input picks the same pair.
std::pair<int, int> far_pair(const ElementMesh& s);

/// Scales X about its centroid so that the real triangles have their 3D area.
void scale_to_area(const ElementMesh& s, Layout& X);

/// The initial planar graph (paper eq. 1-8) pinned down by `constraint`, scaled to the real
/// triangles' 3D area. `pattern` and `solver` are the sheet's; both are overwritten. Throws
/// Error (bad_mesh) when its system cannot be solved or its solution is not finite.
Layout initial_graph(const ElementMesh& s, VertexPattern<Complex>& pattern,
                     numerics::SpdSolver<Complex>& solver, InitialConstraint constraint);

/// A layout that is guaranteed free of flips for a disk: the longest boundary loop on a circle
/// of its 3D length, every other vertex the average of its neighbours (Tutte's embedding).
/// Scaled to the real triangles' 3D area; `cholmod` asks for CHOLMOD. Throws Error (bad_mesh)
/// when its system cannot be solved.
Layout convex_layout(const TriMesh& mesh, const ElementMesh& s, bool cholmod);

}  // namespace blankflat::flatten_detail
