#pragma once
// Countersink: a countersunk or counterbored hole of a sheet-metal part as the CAD stage found
// it; plain data that the export stage turns into marks, labels and the report's list. The
// hole itself is cut at its narrowest section; the countersink is a second operation.

#include <Eigen/Core>
#include <string>

namespace blankflat {

/// A round hole whose wall widens towards one side of the sheet: a cone (countersink) or a step
/// (counterbore).
struct Countersink {
  int face = -1;  ///< the mesh's face tag of the developed face the hole is in
  /// The hole's axis where it meets that face (mm), and the axis' direction (unit).
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::UnitZ();
  double cut_diameter = 0.0;  ///< the narrowest section through the sheet: what is cut, mm
  double diameter = 0.0;      ///< where it opens, mm
  double angle_deg = 0.0;     ///< the cone's included angle; 0 for a counterbore
  std::string side;           ///< the side it opens on: "outer" or "inner"
};

}  // namespace blankflat
