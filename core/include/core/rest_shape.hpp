#pragma once
// The rest shape of a mesh's triangles: the flat shape each would have unstrained.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "core/trimesh.hpp"

namespace blankflat {

/// The corners of every triangle in its rest shape: developed through the chart of its face tag
/// (a cylinder or cone into the plane z = 0, a stretch strip stretched in 3D), else its 3D
/// corners (no chart, or a chart of kind meshed). Corners of neighbouring triangles on one
/// chart agree, so angles and lengths may be compared across them.
std::vector<std::array<Eigen::Vector3d, 3>> rest_corners(const TriMesh& mesh);

}  // namespace blankflat
