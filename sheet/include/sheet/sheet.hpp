#pragma once
// Sheet preparation: turns any triangle sheet into pieces the flattening can take (one
// connected disk each, or a disk with holes) and records every contour on the way.
//
// For each input mesh, in this order:
//  1. degenerate triangles are dropped (repeated corners, height < 1e-8 of the longest edge,
//     repeated triangles);
//  2. cracks narrower than `gap_tolerance` are stitched (close boundary vertices merged,
//     T-junctions sewn), and the user's cut edges are opened;
//  3. the mesh is split into connected components, each its own Sheet; vertices where fans of
//     triangles meet only at a point are duplicated, so every sheet is manifold;
//  4. boundary loops shorter than `min_loop_length` are closed (gaps, not holes);
//  5. loops are classified (rule below); a sheet closed around an axis is cut along a seam;
//  6. holes are filled for the solve (default) or kept.
//
// Loop rule. For a boundary loop, K = 2 pi + sum over its vertices of (pi - theta_v), theta_v
// being the sheet's angle at v, is by Gauss-Bonnet the total curvature of the disk that would
// close the loop. A hole closes like the surface around it continues: K = 0 on a plane,
// cylinder or cone, and small on a gently curved panel. An outer contour gives about 4 pi on a
// nearly flat sheet, the end of a tube 2 pi, the small end of a cone band 2 pi (1 - sin a).
// So: loops with |K| <= hole_curvature are holes; of the others, the one with the largest K
// is the outer contour; any other non-hole loop is an end of a sheet closed around an axis,
// and a seam is cut from the outer contour to it (after which they are one loop). When every
// loop looks like a hole (a nearly closed surface), the one with the largest K is the outer.

#include <vector>

#include "core/trimesh.hpp"

namespace blankflat {

enum class HoleHandling {
  fill,  ///< fill holes with faired filler triangles (kFillerTag): holes pierced after forming
  keep,  ///< leave holes open: flatten the perforated sheet (pre-pierced blank)
  /// The caller chooses per part: keep for a developed sheet-metal solid, whose rest shapes
  /// are exact without filler, fill for a surface. prepare_sheets takes it as fill.
  automatic,
};

/// How a seam was found, in order of preference.
enum class SeamSource {
  cad_edges,  ///< along CAD edges (tagged interior edges, or between two CAD faces)
  straight,   ///< along the sheet's section by a normal plane (a generator on a cylinder or cone),
              ///< edges split where it crosses them
  shortest_edges,  ///< the shortest path over mesh edges (last resort; may zig-zag)
};

struct SheetOptions {
  HoleHandling holes = HoleHandling::fill;  ///< never automatic here: see HoleHandling
  double gap_tolerance = 0.01;   ///< mm: cracks narrower than this are stitched (<= 0: off)
  double min_loop_length = 0.5;  ///< mm: boundary loops shorter than this are gaps, closed
  double hole_curvature = 0.4;   ///< rad: a loop whose closing disk carries at most this is a hole
  /// CAD edges (CadCurve::cad_edge) to cut the mesh open along, e.g. to flatten a closed
  /// skin. They must be interior edges of the mesh that carry an edge tag.
  std::vector<int> cut_edges;
};

/// One seam cut through a sheet.
struct Seam {
  SeamSource source = SeamSource::straight;
  /// The cut's vertices from the outer loop to the other end loop, one copy of each (the
  /// other copy is the vertex at the same position on the other side of the cut).
  std::vector<int> vertices;
};

/// One connected sheet, ready for flatten().
struct Sheet {
  /// Disk topology (holes filled), or a disk with holes (HoleHandling::keep). edge_tags keep
  /// the tags of hole boundary edges even where filler triangles now make them interior.
  TriMesh mesh;
  /// Per vertex of `mesh`: its index in the input mesh, or -1 for a vertex the preparation
  /// inserted (seam crossings, filler interiors). Vertices duplicated by a seam share one.
  std::vector<int> source_vertex;
  /// The outer contour: the loop of boundary vertices, sheet on its left (counter-clockwise
  /// in the flat pattern).
  std::vector<int> outer;
  /// Each hole's boundary in loop order, sheet on its left (clockwise in the flat pattern):
  /// the inner contours of the blank, whether filled or not.
  std::vector<std::vector<int>> holes;
  bool holes_filled = false;
  std::vector<Seam> seams;
  int filler_triangles = 0;
};

/// What the preparation did, over all sheets.
struct SheetReport {
  int sheets = 0;
  int degenerate_triangles = 0;  ///< dropped
  int stitched_vertices = 0;     ///< merged or sewn into an edge to close cracks
  int gaps_closed = 0;           ///< short boundary loops closed
  int split_vertices = 0;        ///< duplicated where fans met at one vertex only
  int holes = 0;
  int holes_filled = 0;
  int filler_triangles = 0;
  int seams = 0;
  int cut_edges = 0;  ///< mesh edges opened for SheetOptions::cut_edges
};

/// Prepares every connected sheet of `mesh` for flattening (see the steps above), in order of
/// each sheet's first input triangle.
/// Throws Error when the mesh has no usable triangle, when a sheet has no boundary at all (a
/// closed skin: the message says how to choose faces or a cut), when a cut edge is not in the
/// mesh, when a sheet still has handles after its seams, or when an option is out of range.
std::vector<Sheet> prepare_sheets(const TriMesh& mesh, const SheetOptions& options = {},
                                  SheetReport* report = nullptr);

}  // namespace blankflat
