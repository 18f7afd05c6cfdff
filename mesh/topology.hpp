#pragma once
// Topology queries on a TriMesh: components, boundary loops, manifoldness, orientation, disks.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "mesh/trimesh.hpp"

namespace blankflat {

/// Edges used by exactly one triangle, chained into closed loops of vertex indices. Each loop
/// runs the way its triangles do (the sheet lies on the left of the loop, seen from the front),
/// so in a flat pattern with counter-clockwise triangles the outer loop is counter-clockwise
/// and hole loops are clockwise. Where a vertex has more than two boundary edges the loops are
/// split there, so every boundary edge is in exactly one loop.
std::vector<std::vector<int>> boundary_loops(const TriMesh& mesh);

/// Connected components through shared edges: per-triangle component id in [0, count).
/// Ids are numbered in order of each component's first triangle.
Eigen::VectorXi triangle_components(const TriMesh& mesh, int* count = nullptr);

}  // namespace blankflat
