#include "flatten/metrics.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "triangle_geometry.hpp"

namespace blankflat {

Distortion measure_distortion(const TriMesh& mesh,
                              const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv) {
  if (uv.rows() != mesh.V.rows())
    throw std::invalid_argument("measure_distortion: uv must have one row per mesh vertex");
  const int nf = mesh.triangle_count();
  const double nan = std::numeric_limits<double>::quiet_NaN();

  Distortion d;
  d.eps1 = Eigen::VectorXd::Constant(nf, nan);
  d.eps2 = Eigen::VectorXd::Constant(nf, nan);

  // Majority orientation first, so that "flipped" means "against the rest".
  std::vector<double> flat_area2(nf, 0.0);
  int positive = 0, negative = 0;
  for (int t = 0; t < nf; ++t) {
    if (is_filler(mesh, t)) continue;
    const Eigen::Vector2d a = uv.row(mesh.F(t, 0)), b = uv.row(mesh.F(t, 1)),
                          c = uv.row(mesh.F(t, 2));
    flat_area2[t] = cross2(b - a, c - a);
    if (flat_area2[t] > 0) ++positive;
    if (flat_area2[t] < 0) ++negative;
  }
  const double sign = negative > positive ? -1.0 : 1.0;

  const std::vector<LocalTriangle> rest = rest_triangles(mesh);
  double area3 = 0.0, area2 = 0.0, abs_area_diff = 0.0, strain2 = 0.0, angle_sum = 0.0;
  int counted = 0;
  d.thinning_max_percent = -std::numeric_limits<double>::infinity();
  for (int t = 0; t < nf; ++t) {
    if (is_filler(mesh, t)) continue;
    const LocalTriangle& ref = rest[t];
    if (ref.too_thin()) continue;  // a degenerate 3D triangle has no angles or strain to compare
    const double a3 = ref.area();
    ++counted;
    const double a2 = sign * 0.5 * flat_area2[t];
    if (a2 <= 0) ++d.flipped_triangles;

    // Mirror the flat triangle when the whole pattern is mirrored, so strains are measured
    // against the pattern's own orientation.
    Eigen::Vector2d p[3];
    for (int k = 0; k < 3; ++k) p[k] = uv.row(mesh.F(t, k)).transpose();
    if (sign < 0)
      for (auto& q : p) q.y() = -q.y();
    const Eigen::Matrix2d F = flatten_detail::deformation_gradient(ref, p[0], p[1], p[2]);
    const auto [s1, s2] = flatten_detail::signed_singular_values(F);
    d.eps1(t) = s1 - 1.0;
    d.eps2(t) = s2 - 1.0;
    const double worst = std::max(std::abs(d.eps1(t)), std::abs(d.eps2(t)));
    strain2 += a3 * worst * worst;
    d.strain_max_percent = std::max(d.strain_max_percent, 100.0 * worst);
    d.thinning_max_percent = std::max(d.thinning_max_percent, 100.0 * (d.eps1(t) + d.eps2(t)));

    const Eigen::Vector2d q3[3] = {Eigen::Vector2d::Zero(), Eigen::Vector2d(ref.a, 0.0),
                                   Eigen::Vector2d(ref.b, ref.c)};
    for (int k = 0; k < 3; ++k) {
      const double beta = flatten_detail::corner_angle(q3[k], q3[(k + 1) % 3], q3[(k + 2) % 3]);
      const double alpha = flatten_detail::corner_angle(p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
      const double r = (alpha - beta) / beta;
      angle_sum += r * r;
    }
    area3 += a3;
    area2 += a2;
    abs_area_diff += std::abs(std::abs(a2) - a3);
  }
  if (counted == 0) {
    d.thinning_max_percent = 0.0;
    return d;
  }
  d.angle = angle_sum / (3.0 * counted);
  d.area = abs_area_diff / area3;
  d.strain_rms_percent = 100.0 * std::sqrt(strain2 / area3);
  d.area_change_percent = 100.0 * (area2 - area3) / area3;
  return d;
}

}  // namespace blankflat
