#include "export/countersinks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/error.hpp"
#include "export/fit.hpp"

namespace blankflat {

namespace {

// How far (mm) a vertex may lie from a hole's cut circle and still be on it: the mesh's nodes on
// a CAD circle lie on it to far better.
constexpr double kOnCircle = 1e-3;

// The flat positions of the vertices of `face`'s triangles on the countersink's cut circle.
std::vector<Eigen::Vector2d> flat_rim(const TriMesh& mesh,
                                      const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv,
                                      const Countersink& c) {
  std::vector<char> taken(static_cast<size_t>(mesh.V.rows()), 0);
  std::vector<Eigen::Vector2d> rim;
  const double radius = 0.5 * c.cut_diameter;
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    if (mesh.face_tags(t) != c.face) continue;
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.F(t, k);
      if (taken[static_cast<size_t>(v)]) continue;
      const Eigen::Vector3d d = mesh.V.row(v).transpose() - c.centre;
      const double along = d.dot(c.axis);
      if (std::abs(along) > kOnCircle || std::abs((d - along * c.axis).norm() - radius) > kOnCircle)
        continue;
      taken[static_cast<size_t>(v)] = 1;
      rim.push_back(uv.row(v).transpose());
    }
  }
  return rim;
}

}  // namespace

std::string countersink_label(const Countersink& c) {
  std::string side = c.side;
  for (char& ch : side) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  if (c.angle_deg > 0.0)
    return fmt::format("CSK Ø{:.4g} {:.4g}° {}", c.diameter, c.angle_deg, side);
  return fmt::format("CBORE Ø{:.4g} {}", c.diameter, side);
}

double countersink_label_height(const CountersinkMark& mark) {
  return std::clamp(0.35 * mark.diameter, 1.5, 5.0);
}

std::vector<int> locate_countersinks(std::vector<Blank>& blanks, const TriMesh& mesh,
                                     const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv,
                                     const std::vector<Countersink>& countersinks) {
  if (uv.rows() != mesh.V.rows()) {
    throw Error(fmt::format("the flat positions have {} rows but the mesh has {} vertices",
                            uv.rows(), mesh.V.rows()));
  }
  std::vector<int> missing;
  for (size_t i = 0; i < countersinks.size(); ++i) {
    const Countersink& c = countersinks[i];
    const CircleFit fit =
        mesh.face_tags.size() == mesh.F.rows() ? fit_circle(flat_rim(mesh, uv, c)) : CircleFit{};
    Blank* home = nullptr;
    if (std::abs(2.0 * fit.radius - c.cut_diameter) < 0.01 * c.cut_diameter + kOnCircle) {
      for (Blank& blank : blanks) {
        for (const Contour& hole : blank.holes) {
          if (inside(fit.centre, tessellate(hole, kOnCircle))) home = &blank;
        }
      }
    }
    if (home == nullptr) {
      missing.push_back(static_cast<int>(i));
      continue;
    }
    home->countersinks.push_back({.countersink = static_cast<int>(i),
                                  .centre = fit.centre,
                                  .diameter = c.diameter,
                                  .label = countersink_label(c)});
  }
  return missing;
}

}  // namespace blankflat
