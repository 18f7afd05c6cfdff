#pragma once
// Internal to cad/: refining one face's triangulation in its parameter plane (CGAL, no
// OpenCASCADE), so that flat and curved faces get triangles no longer than a limit.

#include <Eigen/Core>
#include <array>
#include <functional>
#include <map>
#include <set>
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
  std::vector<Eigen::Vector2d> added;  ///< new interior nodes (same scaled plane)
  /// counter-clockwise; index >= nodes.size() is added[i - nodes.size()]
  std::vector<std::array<int, 3>> triangles;
  /// Nodes at the same place as an earlier node (node, earlier node): the triangles name only
  /// the earlier one.
  std::vector<std::array<int, 2>> merged;
  bool refined = false;  ///< false: the input triangles were kept (the boundary was not closed)
};

/// A face's triangles with each node's parameters and its point on the surface.
struct SurfaceTriangles {
  std::vector<Eigen::Vector2d> uv;
  std::vector<Eigen::Vector3d> points;  ///< mm
  std::vector<std::array<int, 3>> triangles;
  /// Nodes at a pole or apex (a degenerated edge: one point on the surface, a segment of
  /// parameters), with the segment's ends. Along an edge to another node such a node stands
  /// where the segment is nearest that node, so the edge's midpoint stays on its own side.
  std::map<int, std::array<Eigen::Vector2d, 2>> poles;
  /// The periods in u and v of a periodic surface (0: not periodic); a triangle may join
  /// nodes given at both ends of a period.
  Eigen::Vector2d period = Eigen::Vector2d::Zero();
  /// Node pairs {smaller, larger} along the face's CAD edges (a seam may lie inside the face's
  /// triangles): never split, so the edges keep the nodes their other faces weld to.
  std::set<std::array<int, 2>> on_edges;
};

/// Constrained Delaunay triangulation of the nodes with the boundary segments fixed, refined
/// by inserting interior points until no triangle edge exceeds max_edge (about 21 degree
/// minimum angle where the boundary allows). Boundary segments are never split, so the face
/// still meets its neighbours node for node.
/// Triangulates a simple polygon of the face's nodes (`ring`, in either sense in the parameter
/// plane) by cutting ears, each time the ear whose smallest angle on the surface is largest,
/// so that nodes nearly in line along an edge give no slivers. Appends node triples in the
/// ring's sense to `out`. Returns false, appending nothing, when the ring is not a simple
/// polygon in the parameter plane.
bool triangulate_polygon(const std::vector<int>& ring, const SurfaceTriangles& face,
                         std::vector<std::array<int, 3>>& out);

/// True when a triangle with three distinct points is thinner than flatten accepts (smallest
/// height below 1e-10 of the longest edge, as LocalTriangle::too_thin): BRepMesh leaves such
/// slivers along straight edges, with a node on the opposite edge, and splitting them only
/// makes more. Triangles collapsed at a pole (two equal points) are not slivers.
bool has_sliver(const SurfaceTriangles& face);

/// True when the triangles do not all face one way: for some, the 3D normal and the surface
/// normal (`normal_at`, any length, either sense) at their middle in parameters lie on one
/// side, for others on opposite sides, as where a triangulation folds over itself. Triangles
/// collapsed at a pole, and points where the surface has no normal, do not count.
bool turns_over(const SurfaceTriangles& face,
                const std::function<Eigen::Vector3d(const Eigen::Vector2d&)>& normal_at);

/// An open boundary (gaps between pcurves) is detected exactly, by a boundary segment with the
/// face on both sides or on neither, and leaves `refined` false.
RefinedFace refine_in_parameters(const FaceInParameters& face, double max_edge);

/// Splits the edges longer than max_edge (or than the longest unsplittable edge of a triangle
/// they are on), measured between their points on the surface, at
/// their midpoints in the parameter plane (the new node is `surface_at` there), pass after
/// pass until none is longer or max_added nodes were added. A triangle with a split edge has
/// its longest edge split too, and is cut at its longest split edge first, so shapes stay
/// fair; neighbours share each midpoint, so the mesh stays conforming. Edges on one triangle
/// only (the face's boundary) and those `on_edges` are never split.
/// Unlike refine_in_parameters this needs no roughly isometric plane, so it serves faces
/// whose parameters are far from lengths (poles, apexes, squeezed B-splines), starting from
/// a triangulation that is fair on the surface. Returns false, with the face possibly half
/// refined, when it would pass max_added nodes or a parameter midpoint lies far from the
/// middle on the surface (parameters too uneven for splitting to converge).
bool split_long_edges(SurfaceTriangles& face, double max_edge, size_t max_added,
                      const std::function<Eigen::Vector3d(const Eigen::Vector2d&)>& surface_at);

}  // namespace blankflat::cad_detail
