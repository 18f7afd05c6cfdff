#pragma once
// Internal to cad/: refining one face's triangulation in its parameter plane (CGAL, no
// OpenCASCADE), so that flat and gently curved faces get triangles no longer than a limit.

#include <Eigen/Core>
#include <array>
#include <vector>

namespace blankflat::cad_detail {

struct FaceInParameters {
  /// Nodes in (u, v) scaled to approximate lengths: x = u * |dS/du|, y = v * |dS/dv|.
  std::vector<Eigen::Vector2d> nodes;
  /// Boundary segments (node pairs) that must stay as they are: the face's edge polygons.
  std::vector<std::array<int, 2>> boundary;
  /// Triangles before refinement (node triples); kept when refinement is not possible.
  std::vector<std::array<int, 3>> triangles;
  /// Most interior points to add (the plane is only roughly isometric; this bounds the cost
  /// where it is far from it).
  size_t max_added = 100000;
};

struct RefinedFace {
  std::vector<Eigen::Vector2d> added;          ///< new interior nodes (same scaled plane)
  std::vector<std::array<int, 3>> triangles;   ///< counter-clockwise; index >= nodes.size() is added[i - nodes.size()]
  bool refined = false;  ///< false: the input triangles were kept (the boundary was not closed)
};

/// Constrained Delaunay triangulation of the nodes with the boundary segments fixed, refined
/// by inserting interior points until no triangle edge exceeds max_edge (about 21 degree
/// minimum angle where the boundary allows). Boundary segments are never split, so the face
/// still meets its neighbours node for node.
RefinedFace refine_in_parameters(const FaceInParameters& face, double max_edge);

}  // namespace blankflat::cad_detail
