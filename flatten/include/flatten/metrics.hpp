#pragma once
// How much a flat pattern distorts its 3D sheet: the figures of the report.

#include <Eigen/Core>

#include "core/trimesh.hpp"

namespace blankflat {

/// Figures over real triangles only (triangles tagged kFillerTag are excluded).
struct Distortion {
  double angle = 0.0;  ///< (1/3n_f) sum ((alpha - beta)/beta)^2, paper eq. 20 with weights 1/beta^2
  double area = 0.0;   ///< sum |A' - A| / sum A
  double strain_rms_percent = 0.0;    ///< RMS over triangles of max(|eps1|, |eps2|), area-weighted
  double strain_max_percent = 0.0;    ///< max over triangles of max(|eps1|, |eps2|)
  double area_change_percent = 0.0;   ///< (sum A' - sum A) / sum A
  double thinning_max_percent = 0.0;  ///< max over triangles of eps1 + eps2 (thinning = -eps3)
  int flipped_triangles = 0;          ///< flat triangles oriented against the majority
  Eigen::VectorXd eps1;  ///< #F major principal strain (NaN for filler and degenerate triangles)
  Eigen::VectorXd eps2;  ///< #F minor principal strain (NaN for filler and degenerate triangles)
};

/// Measures the flat positions `uv` (#V x 2) of `mesh` against its rest shapes (the charts of
/// its faces, else its 3D triangles). Filler
/// triangles and degenerate ones (smallest height below 1e-10 of the longest edge, whose
/// angles mean nothing) are left out of every figure.
Distortion measure_distortion(const TriMesh& mesh,
                              const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv);

}  // namespace blankflat
