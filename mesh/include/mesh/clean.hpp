#pragma once
// Cleaning a triangle mesh: welding duplicate vertices, dropping degenerate and duplicate
// triangles and unreferenced vertices.

#include <Eigen/Core>

#include "core/trimesh.hpp"

namespace blankflat {

struct CleanOptions {
  /// Vertices closer than this (mm) become one. 1e-4 mm welds the corners an STL file
  /// repeats per triangle, even when an exporter rounded them one float step apart on a
  /// metre-sized part, while staying far below any real feature. 0 merges exact duplicates
  /// only. Merging is greedy in vertex order: each vertex joins the first kept vertex within
  /// the tolerance, so every vertex moves by at most the tolerance.
  double weld_tolerance = 1e-4;
  /// Drop triangles whose height over their longest side is at most this (mm): zero-area
  /// slivers whose corners are (nearly) collinear. Dropping a sliver that closes a T-junction
  /// leaves a crack there; set a negative value to keep every triangle with three distinct
  /// corners. Default: the same 1e-4 mm as welding.
  double degenerate_height = 1e-4;
  /// Drop all but the first of triangles with the same three corners, in either orientation.
  bool remove_duplicates = true;
  /// Drop vertices no triangle uses (and renumber the rest, keeping their order).
  bool remove_unreferenced = true;
};

/// What clean_mesh() changed.
struct CleanReport {
  int welded_vertices = 0;           ///< vertices merged into an earlier one
  int repeated_index_triangles = 0;  ///< triangles with a corner used twice (after welding)
  int zero_area_triangles = 0;       ///< slivers below CleanOptions::degenerate_height
  int duplicate_triangles = 0;       ///< repeats of an earlier triangle
  int unreferenced_vertices = 0;     ///< vertices removed because no triangle uses them
  int dropped_edge_tags = 0;         ///< edge tags whose two ends became one or were removed

  int removed_triangles() const {
    return repeated_index_triangles + zero_area_triangles + duplicate_triangles;
  }
};

struct CleanResult {
  TriMesh mesh;  ///< face_tags, curves, edge_tags and charts carried over (renumbered)
  CleanReport report;
  Eigen::VectorXi vertex_map;       ///< per input vertex: its output vertex, or -1 if removed
  Eigen::VectorXi triangle_source;  ///< per output triangle: the input triangle it is
};

/// Welds, then removes repeated-index, zero-area and duplicate triangles, then unreferenced
/// vertices. Output triangles keep their input order and orientation; a welded vertex takes
/// the position of the first vertex of its group. A mesh whose face_tags do not have one
/// entry per triangle gets kNoFaceTag everywhere. Runs in expected linear time (spatial
/// hashing) plus one sort of the triangles.
/// Throws Error for a negative or non-finite weld tolerance, and when the tolerance is so
/// small against the coordinates that its grid cells cannot be numbered; std::out_of_range
/// when F refers to a vertex outside V (a programming error).
CleanResult clean_mesh(const TriMesh& mesh, const CleanOptions& options = {});

/// Drops the vertices no triangle uses and numbers the others in the order the triangles first
/// use them, renumbering the triangles and the edge tags (a tag on a dropped vertex goes).
/// Returns how many vertices were dropped.
int remove_unused_vertices(TriMesh& mesh);

}  // namespace blankflat
