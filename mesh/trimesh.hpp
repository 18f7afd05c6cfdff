#pragma once
// TriMesh: the plain triangle mesh every stage passes along.

#include <Eigen/Core>
#include <bit>
#include <cstdint>
#include <vector>

namespace blankflat {

/// Tag of a triangle that does not come from a CAD face (a mesh file, or unknown).
inline constexpr int kNoFaceTag = -1;
/// Tag of a triangle added by hole filling; such triangles are excluded from every figure
/// and dropped before the blank's contours are built.
inline constexpr int kFillerTag = -2;

/// What a CAD edge is, as far as export cares: straight lines stay lines, circles become
/// true circles or arcs.
enum class CurveKind { unknown, line, circle, other };

/// A CAD edge that some boundary edges of the mesh lie on.
struct CadCurve {
  int cad_edge = -1;  ///< index of the edge in the CAD file's edge map (1-based, as in OpenCASCADE)
  CurveKind kind = CurveKind::unknown;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< circle centre (mm), circles only
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   ///< circle axis (unit), circles only
  double radius = 0.0;                               ///< circle radius (mm), circles only
};

/// A mesh edge {a, b} (vertex indices, either order) that lies on `curves[curve]`.
struct EdgeTag {
  int a = -1;
  int b = -1;
  int curve = -1;
};

/// Triangle mesh in millimetres. Triangles are counter-clockwise seen from the sheet's front.
/// Plain data: V and F go straight into Eigen or libigl-style code.
struct TriMesh {
  Eigen::Matrix<double, Eigen::Dynamic, 3> V;  ///< #V x 3 vertex positions, mm
  Eigen::Matrix<int, Eigen::Dynamic, 3> F;     ///< #F x 3 vertex indices
  Eigen::VectorXi face_tags;  ///< #F: CAD face index (>= 0), kNoFaceTag or kFillerTag
  std::vector<CadCurve> curves;      ///< CAD edges referred to by edge_tags
  std::vector<EdgeTag> edge_tags;    ///< boundary edges that lie on a known CAD edge

  int vertex_count() const { return static_cast<int>(V.rows()); }
  int triangle_count() const { return static_cast<int>(F.rows()); }
};

/// True when `x` is neither infinite nor NaN, read from its exponent bits: std::isfinite may
/// compare, and comparing a signalling NaN raises FE_INVALID.
inline bool is_finite(double x) {
  constexpr std::uint64_t exponent = 0x7ff0000000000000;
  return (std::bit_cast<std::uint64_t>(x) & exponent) != exponent;
}

/// True when every coefficient of `m` is finite. Eigen's allFinite() computes x - x, which
/// raises FE_INVALID on an infinity and so kills a caller running with floating-point traps;
/// this one raises nothing.
template <class Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) {
  return m.derived().unaryExpr([](double x) { return is_finite(x); }).all();
}

}  // namespace blankflat
