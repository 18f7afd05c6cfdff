#pragma once
// Bend lines of a sheet-metal blank: where each bend's centre lies in the flat pattern, which
// way it bends, and its figures for the press brake.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "core/bend.hpp"
#include "core/trimesh.hpp"
#include "export/blanks.hpp"

namespace blankflat {

/// Which bend lines a drawing shows.
enum class BendLineStyle {
  center,   ///< one centre line per bend (the default)
  tangent,  ///< the two lines where the bend meets its flanges
  both,
  none,
};

inline bool draws_centre_lines(BendLineStyle style) {
  return style == BendLineStyle::center || style == BendLineStyle::both;
}
inline bool draws_tangent_lines(BendLineStyle style) {
  return style == BendLineStyle::tangent || style == BendLineStyle::both;
}

/// What a drawing shows besides the cut contours; the DXF and SVG writers share it.
struct DrawingContent {
  BendLineStyle bend_lines = BendLineStyle::center;
  bool bend_labels = false;   ///< a label beside each bend's centre line ("UP 90° R2.5")
  bool face_lines = false;    ///< CAD face boundaries that are not bends (patch seams, splits)
  bool center_marks = false;  ///< a cross at the centre of each round hole
};

/// The segments to draw of a bend's centre line: its pieces, or start to end.
std::vector<std::array<Eigen::Vector2d, 2>> drawn_pieces(const BendLine& line);

/// True when `line` is where one of the blank's bends meets a flange (a tangent line).
bool is_bend_tangent(const Blank& blank, const FaceLine& line);

/// Where a bend's label goes: centred on `at` (the middle of its baseline), turned by
/// `angle_deg` so it reads from left to right (or upwards), `height` mm high.
struct LabelPlace {
  Eigen::Vector2d at = Eigen::Vector2d::Zero();
  double angle_deg = 0.0;
  double height = 0.0;
};
/// A place beside the centre line, beyond the bend's width, where its label fits inside the
/// blank (outside its holes): as high as 3 % of the blank's larger side (2.5 to 20 mm) or less,
/// but at least 2.5 mm, along the line or else across it, at its middle or nearer an end, on
/// either side; below 2.5 mm (down to 0.5 mm) only where neither fits. None when even that does
/// not fit.
/// One for each of blank.bend_lines, in order, each clear of the contours, of every bend line
/// and of the labels before it.
std::vector<std::optional<LabelPlace>> place_bend_labels(const Blank& blank);

/// Finds the centre line of every bend of `bends` in the flat pattern `uv` (#V x 2, mm) of
/// `mesh` and adds it to the blank it lies in, the blanks' lines ordered left to right (then
/// bottom to top) by their midpoints. The centre is the iso-line half-way across the bend's
/// face in its chart (half its sweep about the axis; half a sharp bend's strip), cut from the
/// flat triangles and fitted with a straight line; it spans the bend's developed extent. Where
/// notches open to the outline cut the bend zone so that the line's middle lies off the blank,
/// the line is kept as its pieces on the blank (BendLine::pieces).
/// A bend is `up` when its face is concave on the mesh's front, which is the side of the
/// sheet a drawing of the blank shows (orient_blanks lays every sheet front up): the flanges
/// then rise towards the viewer. Bends whose face has no triangles or no chart in `mesh` get
/// no line. Throws Error when uv does not match the mesh.
void locate_bend_lines(std::vector<Blank>& blanks, const TriMesh& mesh,
                       const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv,
                       const std::vector<SheetBend>& bends);

/// The press-brake figures of a bend in a sheet of thickness `thickness` (mm).
struct BendFigures {
  /// The neutral arc length: angle x (inner radius + K t), mm.
  double allowance_mm = 0.0;
  /// 2 x outside setback - allowance, the outside setback being (inner radius + t) tan(angle / 2):
  /// what the outside flange lengths exceed the blank by. None at 180 degrees and beyond.
  std::optional<double> deduction_mm;
};
BendFigures bend_figures(const SheetBend& bend, double thickness);

}  // namespace blankflat
