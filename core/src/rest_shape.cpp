#include "core/rest_shape.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <unordered_map>

namespace blankflat {

namespace {

Eigen::Vector3d radial_part(const FaceChart& c, const Eigen::Vector3d& p) {
  const Eigen::Vector3d w = p - c.origin;
  return w - w.dot(c.direction) * c.direction;
}

// One corner in the chart's flat plane (z = 0), its angle about the axis measured from
// `reference`, the radial part of another corner: a triangle across the seam of a closed face
// then does not wrap.
Eigen::Vector3d developed(const FaceChart& c, const Eigen::Vector3d& p,
                          const Eigen::Vector3d& reference) {
  if (c.kind == FaceChart::Kind::stretch)
    return p + (c.factor - 1.0) * p.dot(c.direction) * c.direction;
  const Eigen::Vector3d radial = radial_part(c, p);
  const double angle = std::atan2(c.direction.dot(reference.cross(radial)), reference.dot(radial));
  if (c.kind == FaceChart::Kind::cylinder)
    return {c.radius * angle, (p - c.origin).dot(c.direction), 0.0};
  const double slant = (p - c.origin).dot(c.direction) * c.cos_half_angle +
                       radial.norm() * c.sin_half_angle + c.slant_offset;
  const double polar = angle * c.sin_half_angle;
  return {slant * std::cos(polar), slant * std::sin(polar), 0.0};
}

}  // namespace

std::vector<std::array<Eigen::Vector3d, 3>> rest_corners(const TriMesh& mesh) {
  std::unordered_map<int, const FaceChart*> chart_of;
  for (const FaceChart& c : mesh.charts) chart_of.emplace(c.face, &c);
  const int nf = mesh.triangle_count();
  const bool tagged = mesh.face_tags.size() == nf;
  std::vector<std::array<Eigen::Vector3d, 3>> corners(static_cast<size_t>(nf));
  for (int t = 0; t < nf; ++t) {
    std::array<Eigen::Vector3d, 3>& p = corners[static_cast<size_t>(t)];
    for (int k = 0; k < 3; ++k) p[k] = mesh.V.row(mesh.F(t, k)).transpose();
    const auto it = tagged ? chart_of.find(mesh.face_tags(t)) : chart_of.end();
    if (it == chart_of.end() || it->second->kind == FaceChart::Kind::meshed) continue;
    const FaceChart& c = *it->second;
    // Angles are measured from the corner farthest from the axis: a corner on it (a cone's
    // apex) has no direction.
    Eigen::Vector3d reference = radial_part(c, p[0]);
    for (int k = 1; k < 3; ++k) {
      const Eigen::Vector3d r = radial_part(c, p[k]);
      if (r.squaredNorm() > reference.squaredNorm()) reference = r;
    }
    for (auto& q : p) q = developed(c, q, reference);
  }
  return corners;
}

std::vector<LocalTriangle> rest_triangles(const TriMesh& mesh) {
  const std::vector<std::array<Eigen::Vector3d, 3>> corners = rest_corners(mesh);
  std::vector<LocalTriangle> rest;
  rest.reserve(corners.size());
  for (const auto& p : corners) rest.push_back(local_triangle(p[0], p[1], p[2]));
  return rest;
}

}  // namespace blankflat
