#pragma once
// The blanks of a flat pattern: per connected sheet one outer contour (counter-clockwise),
// its inner contours (clockwise) and the feature lines inside it, simplified to lines, arcs
// and circles within a chordal tolerance and checked for crossings.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "core/trimesh.hpp"
#include "export/contour.hpp"

namespace blankflat {

struct ContourOptions {
  /// Chordal tolerance, mm: no written curve is farther than this from the flat boundary.
  double tolerance = 0.01;
  bool fit_arcs = true;     ///< replace runs of boundary edges by arcs where one fits
  bool fit_circles = true;  ///< write round holes (CAD circles, or untagged round loops) as circles
  /// Face lines: the interior edges where two CAD faces meet (a bend's tangent lines, and
  /// plain face boundaries), as open curves.
  bool face_lines = true;
  /// Cut each corner where two bends meet without a relief as the flange ends' lines extended
  /// until they meet, as sheet-metal CAD draws flat patterns (close_bend_corners), rather than
  /// as the slit their exact development leaves.
  bool close_bend_corners = true;
};

/// A line inside a blank where two CAD faces meet.
struct FaceLine {
  Contour curve;                 ///< open
  int face_a = -1, face_b = -1;  ///< the two faces' tags, face_a < face_b
};

/// A bend's centre line in a blank: the middle of its developed width, where a press brake's
/// punch meets the sheet.
struct BendLine {
  /// Indices into the part's bend list: one, or several faces of one bend (a hole across a
  /// bend cuts its face in two); the first gives the figures.
  std::vector<int> bends;
  std::vector<int> faces;  ///< their face tags
  Eigen::Vector2d start = Eigen::Vector2d::Zero(), end = Eigen::Vector2d::Zero();  ///< mm
  /// Where a notch open to the outline cuts the bend zone, the pieces of start-end on the
  /// blank, in order; empty when the whole line is (see drawn_pieces()).
  std::vector<std::array<Eigen::Vector2d, 2>> pieces;
  double width = 0.0;  ///< the bend's developed width across the line, mm
  bool up = true;      ///< the flanges rise towards whoever looks at the drawing
  std::string label;   ///< e.g. "UP 90° R2.5" (UTF-8)
};

/// A countersink or counterbore in a blank, a second operation after cutting: its hole is
/// cut at the narrowest section, and the mark is a circle of the diameter where it opens.
struct CountersinkMark {
  int countersink = -1;                              ///< index into the part's countersink list
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< mm
  double diameter = 0.0;                             ///< mm
  std::string label;                                 ///< e.g. "CSK Ø6.6 90° OUTER" (UTF-8)
};

/// A formed feature in a blank (an emboss, a bead), made by a form tool after cutting: the
/// outline of its foot, drawn on the FORMS layer, never cut.
struct FormMark {
  int form = -1;                 ///< index into the part's form list
  std::vector<Contour> outline;  ///< its foot: one closed contour, or the pieces of it
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< the middle of the foot, mm
  Eigen::Vector2d size = Eigen::Vector2d::Zero();    ///< the foot's extent along x and y, mm
  std::string label;                                 ///< e.g. "FORM UP H3.7"
};

/// One blank: a connected sheet of the flat pattern.
struct Blank {
  Contour outer;                     ///< closed, counter-clockwise
  std::vector<Contour> holes;        ///< closed, clockwise
  std::vector<FaceLine> face_lines;  ///< bend tangent lines and other face boundaries
  std::vector<BendLine> bend_lines;  ///< filled by locate_bend_lines(), ordered along the blank
  std::vector<CountersinkMark> countersinks;  ///< filled by locate_countersinks()
  std::vector<FormMark> forms;                ///< filled by locate_forms()
  int component = 0;       ///< id of its triangles in triangle_components(real triangles)
  int closed_corners = 0;  ///< corners between two bends cut as their flange ends meet
                           ///< (close_bend_corners)
  std::vector<std::string> warnings;  ///< what the simplification could not honour exactly
};

/// Builds the blanks of `mesh` laid flat at `uv` (#V x 2, mm). Filler triangles (kFillerTag)
/// are dropped first, so filled holes are holes again. Boundary edges tagged as CAD lines
/// become single straight segments when they are straight within the tolerance; CAD circles
/// (or, with no tags, loops that are round including their chord midpoints) become circles;
/// the rest is fitted with lines and arcs. A face line runs between one pair of faces. Blanks
/// are ordered by component id; their bend lines are left empty.
///
/// Throws Error when uv does not match the mesh or is not finite, when no real triangle is
/// left, when a sheet lies mirrored (clockwise triangles), or when the written contours would
/// cross or touch themselves or each other: such a blank cannot be cut, and it is never
/// returned.
std::vector<Blank> extract_blanks(const TriMesh& mesh,
                                  const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv,
                                  const ContourOptions& options = {});

/// Throws Error naming the place when any two segments of the blank's contours (arcs
/// tessellated within tolerance / 4) cross, touch or overlap, other than consecutive segments
/// of one contour at their shared end; or when the outer contour is not counter-clockwise or a
/// hole is not clockwise or not inside the outer contour. `name` prefixes the message.
void check_blank(const Blank& blank, double tolerance, const std::string& name);

}  // namespace blankflat
