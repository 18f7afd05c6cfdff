#pragma once
// FormFeature: a formed feature of a sheet-metal part that stands inside one flat face (an
// emboss, a bead, a drawn cup in a flange), as the CAD stage found it; plain data that the
// export stage turns into a mark, a label and the report's list. A form tool makes it after
// the blank is cut.

#include <Eigen/Core>
#include <vector>

namespace blankflat {

struct FormFeature {
  int base = -1;                ///< the mesh's face tag of the flat face it stands in
  std::vector<int> faces;       ///< its own faces' tags
  std::vector<int> foot_edges;  ///< its foot's CAD edges, numbered as CadCurve::cad_edge
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< the middle of its foot, mm
  double height = 0.0;                               ///< how far it stands out of its base face, mm
  bool up = true;  ///< it rises towards whoever looks at the drawing, as up bends do
  /// In the blank's mesh, flattened into its foot with the strain it needs; else left out of
  /// the blank, which has a hole there (--forms outline).
  bool meshed = true;
};

}  // namespace blankflat
