#pragma once
// A 2-D drawing as DXF holds it: layers, and the lines, curves and texts on them. What the DXF
// writer writes, the DXF reader reads, and nesting moves onto sheets.

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "export/contour.hpp"

namespace blankflat {

/// How a line is drawn. The writer names CENTER and DASHED after the drawing's size (CENTER2,
/// DASHEDTINY, ...); the reader maps every CENTER... name to center, DASHED... and HIDDEN... to
/// dashed.
enum class LineStyle {
  by_layer,    ///< the layer's (entities only)
  continuous,  ///< solid: what a cutter cuts
  center,      ///< long and short dashes: bend centre lines
  dashed,      ///< dashes: bend tangent lines, countersinks, form feet
};

struct DrawingLayer {
  /// As the DXF file writes it: ASCII, other characters as \U+XXXX escapes. Layer names compare
  /// without regard to ASCII case, as DXF readers take them (find_layer).
  std::string name;
  int colour = 7;                           ///< AutoCAD colour index, 1..255
  LineStyle style = LineStyle::continuous;  ///< never by_layer
};

/// One entity of a drawing, in millimetres.
struct DrawingEntity {
  enum class Kind {
    line,   ///< a LINE: curve holds its two points, open, bulge 0
    curve,  ///< a polyline or arc (open or closed, with bulges) or a circle (is_circle)
    text,   ///< a TEXT: at, height, angle_deg, centred, text
  };
  Kind kind = Kind::curve;
  int layer = 0;  ///< index into Drawing::layers
  LineStyle style = LineStyle::by_layer;
  int colour = 0;  ///< AutoCAD colour index 1..255; 0: the layer's
  Contour curve;   ///< lines and curves
  /// Texts: the insertion point, the left end of the baseline (centred: its middle).
  Eigen::Vector2d at = Eigen::Vector2d::Zero();
  double height = 0.0;     ///< texts: letter height
  double angle_deg = 0.0;  ///< texts: the baseline's direction, counter-clockwise from +x
  bool centred = false;    ///< texts: centred on `at`
  std::string text;        ///< texts: as the DXF file writes it (ASCII, \U+XXXX escapes)
};

struct Drawing {
  std::vector<DrawingLayer> layers;
  std::vector<DrawingEntity> entities;
};

/// `utf8` as DXF text and layer names take it: ASCII, other characters as \U+XXXX escapes (so
/// the file stays plain ASCII whatever code page the reader assumes), control characters as
/// spaces, characters beyond U+FFFF as '?'.
std::string dxf_text(const std::string& utf8);

/// How the entity is drawn: its own style, else its layer's (never by_layer; a layer index out
/// of range throws std::out_of_range).
LineStyle style_of(const Drawing& drawing, const DrawingEntity& entity);

/// The index of the layer named `name` (ASCII case ignored), -1 when there is none.
int find_layer(const Drawing& drawing, std::string_view name);

/// `drawing` turned about the origin by `rotation_deg` counter-clockwise, then shifted by
/// `offset`: every point, circle centre and text position; text angles turn too, bulges stay.
/// A turn by a multiple of 90 degrees is exact (x, y becomes -y, x and so on), as a nest checked
/// to 0.001 mm needs.
Drawing moved(const Drawing& drawing, double rotation_deg, const Eigen::Vector2d& offset);

/// Adds `from`'s entities to `to`, each on the layer of its layer's name in `to` (find_layer);
/// layers `to` lacks are added, so a layer both have keeps `to`'s colour and style.
void append(Drawing& to, const Drawing& from);

/// The entity's axis-aligned bounding box (min, max): its curve's, exact for arcs, or for a
/// text the box of its baseline, height high and 0.7 height per character long, turned by its
/// angle.
std::pair<Eigen::Vector2d, Eigen::Vector2d> bounding_box(const DrawingEntity& entity);

/// The union of the entities' boxes; both corners zero for a drawing without entities.
std::pair<Eigen::Vector2d, Eigen::Vector2d> bounding_box(const Drawing& drawing);

}  // namespace blankflat
