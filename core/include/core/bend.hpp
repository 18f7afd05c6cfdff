#pragma once
// SheetBend: one bend of a sheet-metal part as the CAD stage developed it; plain data that the
// export stage turns into bend lines, labels and the report's bend list.

#include <string>

namespace blankflat {

/// One bend of a sheet-metal solid as it was developed.
struct SheetBend {
  /// The mesh's face tag of the bend: the meshed side's bend face; for a sharp bend, the strip
  /// that stands in for it (tagged with the other side's bend face).
  int face = -1;
  /// "cylinder", "cone", or "sharp": no inner radius (the meshed side holds its inner corner,
  /// or its outer face of radius t)
  std::string shape;
  double inner_radius = 0.0;  ///< mm (a cone's at the middle of its face)
  double angle_deg =
      0.0;  ///< bend angle (a cylinder's or cone's sweep about its axis), 90 for a right angle
  /// The K it develops at: arc length angle x (inner_radius + K t). On an inner or outer side,
  /// that side's own radius: 0 where the side holds the bend's inner face or sharp corner, 1
  /// where it holds its outer face.
  double k_factor = 0.5;
};

}  // namespace blankflat
