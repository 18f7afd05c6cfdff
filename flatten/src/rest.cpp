#include "core/rest_shape.hpp"
#include "element.hpp"

namespace blankflat::detail {

std::vector<LocalTriangle> rest_triangles(const TriMesh& mesh) {
  const std::vector<std::array<Eigen::Vector3d, 3>> corners = rest_corners(mesh);
  std::vector<LocalTriangle> rest;
  rest.reserve(corners.size());
  for (const auto& p : corners) rest.push_back(local_triangle(p[0], p[1], p[2]));
  return rest;
}

}  // namespace blankflat::detail
