#include "occt_congruent.hpp"

#include <BRepGProp.hxx>
#include <BRep_Tool.hxx>
#include <Eigen/Dense>
#include <GProp_GProps.hxx>
#include <GProp_PrincipalProps.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <algorithm>
#include <cmath>
#include <vector>

namespace blankflat::cad_detail {

namespace {

struct Inertia {
  double volume = 0.0;
  Eigen::Vector3d centre, moments;
  Eigen::Matrix3d axes;  // columns: the principal axes, in the order of `moments`
};

Inertia inertia_of(const TopoDS_Shape& shape) {
  GProp_GProps props;
  BRepGProp::VolumeProperties(shape, props);
  const GProp_PrincipalProps principal = props.PrincipalProperties();
  Inertia out;
  out.volume = props.Mass();
  const gp_Pnt c = props.CentreOfMass();
  out.centre = {c.X(), c.Y(), c.Z()};
  principal.Moments(out.moments[0], out.moments[1], out.moments[2]);
  const gp_Vec axes[3] = {principal.FirstAxisOfInertia(), principal.SecondAxisOfInertia(),
                          principal.ThirdAxisOfInertia()};
  for (int i = 0; i < 3; ++i)
    out.axes.col(i) = Eigen::Vector3d(axes[i].X(), axes[i].Y(), axes[i].Z()).normalized();
  return out;
}

std::vector<Eigen::Vector3d> vertices_of(const TopoDS_Shape& shape) {
  TopTools_IndexedMapOfShape map;
  TopExp::MapShapes(shape, TopAbs_VERTEX, map);
  std::vector<Eigen::Vector3d> points;
  for (int i = 1; i <= map.Extent(); ++i) {
    const gp_Pnt p = BRep_Tool::Pnt(TopoDS::Vertex(map(i)));
    points.emplace_back(p.X(), p.Y(), p.Z());
  }
  return points;
}

int count(const TopoDS_Shape& shape, TopAbs_ShapeEnum kind) {
  TopTools_IndexedMapOfShape map;
  TopExp::MapShapes(shape, kind, map);
  return map.Extent();
}

bool close(double x, double y, double relative) {
  return std::abs(x - y) <= relative * std::max({std::abs(x), std::abs(y), 1e-12});
}

// Every point of `moved` lies within `tolerance` of a point of `target` (sorted by x).
bool covered(const std::vector<Eigen::Vector3d>& moved, const std::vector<Eigen::Vector3d>& target,
             double tolerance) {
  for (const Eigen::Vector3d& p : moved) {
    auto it = std::lower_bound(target.begin(), target.end(), p.x() - tolerance,
                               [](const Eigen::Vector3d& q, double x) { return q.x() < x; });
    bool found = false;
    for (; it != target.end() && it->x() <= p.x() + tolerance && !found; ++it)
      found = (*it - p).norm() <= tolerance;
    if (!found) return false;
  }
  return true;
}

}  // namespace

bool congruent(const TopoDS_Shape& a, const TopoDS_Shape& b, double tolerance) {
  if (count(a, TopAbs_FACE) != count(b, TopAbs_FACE) ||
      count(a, TopAbs_VERTEX) != count(b, TopAbs_VERTEX))
    return false;
  const Inertia ia = inertia_of(a), ib = inertia_of(b);
  constexpr double kRelative = 1e-4;  // far above the integration's error, far below a change
  if (!close(ia.volume, ib.volume, kRelative)) return false;
  for (int i = 0; i < 3; ++i) {
    if (!close(ia.moments[i], ib.moments[i], kRelative)) return false;
  }
  std::vector<Eigen::Vector3d> pa = vertices_of(a), pb = vertices_of(b);
  std::sort(pb.begin(), pb.end(),
            [](const Eigen::Vector3d& p, const Eigen::Vector3d& q) { return p.x() < q.x(); });
  // Each principal axis may map onto +/- its partner: the four proper rotations among the eight.
  for (int signs = 0; signs < 8; ++signs) {
    Eigen::Matrix3d flip = Eigen::Matrix3d::Identity();
    for (int i = 0; i < 3; ++i) flip(i, i) = (signs >> i & 1) ? -1.0 : 1.0;
    const Eigen::Matrix3d rotation = ib.axes * flip * ia.axes.transpose();
    if (rotation.determinant() < 0) continue;
    std::vector<Eigen::Vector3d> moved;
    moved.reserve(pa.size());
    for (const Eigen::Vector3d& p : pa) moved.push_back(ib.centre + rotation * (p - ia.centre));
    if (covered(moved, pb, tolerance)) return true;
  }
  return false;
}

}  // namespace blankflat::cad_detail
