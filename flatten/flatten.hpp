#pragma once
// Flattening of a 3D triangle sheet by the linear-elastic finite-element method of
// Chen, Wei and Bao (2011): an initial planar graph that keeps the angles and length ratios of
// adjacent edges (paper eq. 1-8), then Newton-Raphson release of the internal forces of
// co-rotated constant-strain triangles (eq. 9-18).

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "flatten/metrics.hpp"
#include "mesh/trimesh.hpp"

namespace blankflat {

/// `paper` reproduces the paper's choices (edge-aligned element frames, its relaxation and
/// tolerances); `standard` is blankflat's default (see FlattenOptions for what differs).
enum class FlattenMethod { standard, paper };

/// How the initial planar graph is pinned down (paper eq. 5).
enum class InitialConstraint {
  two_nodes,  ///< a well-separated vertex pair placed at its true 3D distance
  region,     ///< a patch of triangles around a seed, laid out exactly and held
};

/// One Newton-Raphson step, as reported to FlattenOptions::progress and in the history.
struct IterationInfo {
  int iteration = 0;
  double displacement_norm = 0.0;  ///< paper eq. 17, mm
  double force_norm = 0.0;         ///< paper eq. 18, N
  double step = 1.0;               ///< relaxation actually applied
};

struct FlattenOptions {
  FlattenMethod method = FlattenMethod::standard;
  InitialConstraint constraint = InitialConstraint::two_nodes;
  double youngs_modulus = 210000.0;  ///< E in N/mm^2 (MPa); steel. Uniform E does not change the shape.
  double poisson = 0.3;              ///< Poisson ratio nu, in [0, 0.5)
  double thickness = 1.0;            ///< sheet thickness h, mm. Uniform h does not change the shape.
  double filler_stiffness = 1e-3;    ///< stiffness factor of filler triangles (kFillerTag)
  // The remaining defaults are documented in flatten.cpp next to where they act; a negative
  // value means "the method's own default".
  double relaxation = -1.0;          ///< omega of paper eq. 16
  double displacement_tolerance = -1.0;  ///< epsilon of paper eq. 17, mm
  double force_tolerance = -1.0;         ///< gamma of paper eq. 18, N
  int max_iterations = 100;
  bool use_cholmod = true;  ///< use CHOLMOD when built with it; else Eigen's SimplicialLDLT
  std::function<void(const IterationInfo&)> progress;  ///< called after every iteration
};

/// The flat pattern and how it was reached.
struct FlatResult {
  Eigen::Matrix<double, Eigen::Dynamic, 2> uv;  ///< #V x 2 flat positions, mm
  bool converged = false;
  int iterations = 0;
  double initial_seconds = 0.0;
  double fem_seconds = 0.0;
  std::vector<IterationInfo> history;
  Distortion distortion;  ///< figures of the final pattern over real (non-filler) triangles
};

/// Flattens one connected sheet (a disk, or a disk with holes). Never returns a flipped
/// triangle; non-convergence is reported in the result, not thrown.
/// Throws Error when the mesh is empty, not connected, has no boundary, has degenerate
/// triangles or non-finite coordinates, or an option is out of range.
FlatResult flatten(const TriMesh& mesh, const FlattenOptions& options = {});

}  // namespace blankflat
