#pragma once
// The opening of every SVG export/ writes, shared by its writers; and the frame, numbers and
// line width the blanks' drawing and the strain map share.

#include <Eigen/Core>
#include <iosfwd>
#include <string>

namespace blankflat::export_detail {

/// The XML declaration, an <svg> element width x height mm with a viewBox in mm and
/// `attributes` (e.g. a font) added, and the title when there is one.
void open_svg(std::ostream& out, double width, double height, const std::string& title,
              const std::string& attributes = "");

/// A coordinate or length in user units (mm): six decimals, a negative zero written as 0.
std::string svg_number(double v);

/// Flat millimetres (y up) to SVG user units (y down), the box's top-left corner at the margin.
struct SvgFrame {
  Eigen::Vector2d lo, hi;
  double margin;
  double width() const { return hi.x() - lo.x() + 2.0 * margin; }
  double height() const { return hi.y() - lo.y() + 2.0 * margin; }
  Eigen::Vector2d map(const Eigen::Vector2d& p) const {
    return {p.x() - lo.x() + margin, hi.y() - p.y() + margin};
  }
};

/// Stroke width in mm for a drawing whose larger side is `size` mm. A thousandth of it shows as
/// about a pixel when the picture is fitted to a screen; at least 0.2 mm (0.75 px at 96 dpi at
/// true size) and at most 1 mm, so small holes stay open, but never more than a hundredth of
/// the drawing. A width in mm, not a non-scaling one: Chromium reads a non-scaling stroke's
/// width in screen pixels, librsvg in user units (mm).
double svg_line_width(double size);

}  // namespace blankflat::export_detail
