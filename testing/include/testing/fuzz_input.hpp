#pragma once
// Turning a fuzzer's bytes into small meshes: a reader that never runs out (missing bytes read
// as zero) and a generator of jittered, partly removed triangle grids, which reach much more
// of the contour and flattening code than raw index soup does.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/geometry.hpp"
#include "core/trimesh.hpp"
#include "flatten/flatten.hpp"

namespace blankflat::fuzz {

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}

  std::uint8_t byte() { return p_ == end_ ? 0 : *p_++; }
  bool bit() { return (byte() & 1) != 0; }
  /// A value in [0, n).
  int below(int n) { return byte() % n; }
  /// A signed value in [-128, 127] times `scale`.
  double offset(double scale) { return static_cast<std::int8_t>(byte()) * scale; }
  /// Eight raw bytes as a double: any bit pattern, NaN and infinities included.
  double raw_double() {
    std::uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits |= std::uint64_t{byte()} << (8 * i);
    double x;
    std::memcpy(&x, &bits, sizeof x);
    return x;
  }
  bool empty() const { return p_ == end_; }

 private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

/// An nx x ny grid of 10 mm squares in the xy plane, each split into two counter-clockwise
/// triangles along a diagonal the bytes choose, some triangles removed (holes, notches,
/// separate pieces, corner contacts), every vertex moved by up to `jitter` mm in x and y and
/// lifted by a height from the bytes when `lift`. Face tags are a CAD face (0..3), none or
/// filler; a few boundary-looking edges get CAD curve tags (lines and circles).
inline TriMesh grid_sheet(Bytes& in, bool lift) {
  const int nx = 2 + in.below(6), ny = 2 + in.below(6);
  const double jitter = in.below(4) * 0.012;  // up to 3.8 mm of a 10 mm cell at 127
  const double height = in.below(4) * 0.05;
  TriMesh m;
  m.V.resize((nx + 1) * (ny + 1), 3);
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const int v = j * (nx + 1) + i;
      m.V(v, 0) = 10.0 * i + in.offset(jitter);
      m.V(v, 1) = 10.0 * j + in.offset(jitter);
      m.V(v, 2) = lift ? in.offset(height) : 0.0;
    }
  }
  std::vector<int> corners, tags;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 2, d = a + nx + 1;
      const std::uint8_t shape = in.byte(), kind = in.byte();
      const bool diagonal_ac = (shape & 1) != 0;
      const int halves[2][3] = {{a, b, diagonal_ac ? c : d}, {diagonal_ac ? a : b, c, d}};
      for (int h = 0; h < 2; ++h) {
        if ((shape >> (1 + 3 * h) & 7) == 0) continue;  // removed: 1 in 8
        corners.insert(corners.end(), halves[h], halves[h] + 3);
        const int tag = (kind >> (3 * h)) & 7;
        tags.push_back(tag < 4 ? tag : tag == 6 ? kFillerTag : kNoFaceTag);
      }
    }
  }
  m.F.resize(static_cast<Eigen::Index>(corners.size() / 3), 3);
  m.face_tags.resize(m.F.rows());
  for (Eigen::Index t = 0; t < m.F.rows(); ++t) {
    for (int k = 0; k < 3; ++k) m.F(t, k) = corners[3 * t + k];
    m.face_tags[t] = tags[t];
  }
  const int curves = in.below(3);
  for (int c = 0; c < curves; ++c) {
    CadCurve curve;
    curve.cad_edge = c + 1;
    curve.kind = static_cast<CurveKind>(in.below(4));
    const double x = in.offset(0.5);  // apart: a constructor's arguments have no fixed order
    curve.centre = Eigen::Vector3d(x, in.offset(0.5), 0.0);
    curve.radius = in.byte() * 0.25;
    m.curves.push_back(curve);
  }
  // Tags on grid edges (some on the boundary, some inside, some naming no curve).
  const int tagged = m.curves.empty() ? 0 : in.below(8);
  for (int e = 0; e < tagged && m.F.rows() > 0; ++e) {
    const int t = in.byte() % static_cast<int>(m.F.rows()), k = in.below(3);
    m.edge_tags.push_back(
        {m.F(t, k), m.F(t, (k + 1) % 3), in.below(static_cast<int>(m.curves.size()))});
  }
  return m;
}

/// Area of the real (not filler) triangles of `mesh` laid flat at `uv`: what the blank's
/// contours must enclose.
inline double real_flat_area(const TriMesh& mesh,
                             const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv) {
  double area = 0.0;
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    if (mesh.face_tags[t] == kFillerTag) continue;
    const Eigen::Vector2d a = uv.row(mesh.F(t, 0)), b = uv.row(mesh.F(t, 1)),
                          c = uv.row(mesh.F(t, 2));
    area += 0.5 * orient2d(a, b, c);
  }
  return area;
}

/// Up to 12 vertices at random small coordinates and up to 16 triangles on them: non-manifold,
/// disconnected, closed and degenerate meshes all come out of this.
inline TriMesh triangle_soup(Bytes& in) {
  TriMesh m;
  const int nv = 3 + in.below(10), nf = 1 + in.below(16);
  m.V.resize(nv, 3);
  for (int v = 0; v < nv; ++v)
    for (int d = 0; d < 3; ++d) m.V(v, d) = in.offset(0.1);
  m.F.resize(nf, 3);
  for (int t = 0; t < nf; ++t)
    for (int k = 0; k < 3; ++k) m.F(t, k) = in.below(nv);
  m.face_tags = Eigen::VectorXi::Constant(nf, kNoFaceTag);
  return m;
}

/// What fuzz_flatten flattens: options and a mesh, which is a lifted grid sheet, a triangle soup
/// or a grid sheet with one arbitrary coordinate (NaN, infinite, huge).
struct FlattenCase {
  FlattenOptions options;
  TriMesh mesh;
};

inline FlattenCase flatten_case(Bytes& in) {
  FlattenCase c;
  const int mode = in.below(4);
  c.options.method = in.bit() ? FlattenMethod::paper : FlattenMethod::standard;
  c.options.constraint = in.bit() ? InitialConstraint::region : InitialConstraint::two_nodes;
  c.options.max_iterations = 1 + in.below(30);
  c.mesh = mode == 2 ? triangle_soup(in) : grid_sheet(in, true);
  if (mode == 3) {
    // One read per statement: the order of a call's arguments is up to the compiler, and the
    // same bytes must give the same case in the clang fuzz build and the gcc tests.
    const double value = in.raw_double();
    const int row = in.below(static_cast<int>(c.mesh.V.rows()));
    const int column = in.below(3);
    c.mesh.V(row, column) = value;
  }
  return c;
}

}  // namespace blankflat::fuzz
