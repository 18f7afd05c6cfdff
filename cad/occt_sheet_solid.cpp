#include "cad/occt_sheet_solid.hpp"

#include <BRepAdaptor_Surface.hxx>
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepClass_FaceClassifier.hxx>
#include <BRepExtrema_DistShapeShape.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Geom2d_Curve.hxx>
#include <Poly_Triangulation.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <gp_Cylinder.hxx>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>

#include "cad/occt_shapes.hpp"

namespace blankflat::cad_detail {

namespace {

// Outward normal of `face` (as oriented in its solid) at surface parameters (u, v).
bool oriented_normal(const BRepAdaptor_Surface& surface, const TopoDS_Face& face, double u, double v,
                     gp_Pnt& point, gp_Vec& normal) {
  gp_Vec du, dv;
  surface.D1(u, v, point, du, dv);
  normal = du.Crossed(dv);
  if (normal.Magnitude() < 1e-12) return false;
  normal.Normalize();
  if (face.Orientation() == TopAbs_REVERSED) normal.Reverse();
  return true;
}

bool normal_on_edge(const TopoDS_Edge& edge, const TopoDS_Face& face, gp_Vec& normal) {
  double first = 0.0, last = 0.0;
  const Handle(Geom2d_Curve) pcurve = BRep_Tool::CurveOnSurface(edge, face, first, last);
  if (pcurve.IsNull()) return false;
  const gp_Pnt2d uv = pcurve->Value(0.5 * (first + last));
  gp_Pnt point;
  return oriented_normal(BRepAdaptor_Surface(face), face, uv.X(), uv.Y(), point, normal);
}

// Whether the material angle at the edge between f1 and f2 exceeds 180 degrees (an inner
// corner): a point just inside f1 lies above f2's tangent plane.
bool concave_edge(const TopoDS_Edge& edge, const TopoDS_Face& f1, const TopoDS_Face& f2) {
  double first = 0.0, last = 0.0;
  const Handle(Geom2d_Curve) pcurve = BRep_Tool::CurveOnSurface(edge, f1, first, last);
  gp_Vec n2;
  if (pcurve.IsNull() || !normal_on_edge(edge, f2, n2)) return false;
  gp_Pnt2d uv;
  gp_Vec2d d;
  pcurve->D1(0.5 * (first + last), uv, d);
  if (d.Magnitude() < 1e-12) return false;
  d.Normalize();
  double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
  BRepTools::UVBounds(f1, u0, u1, v0, v1);
  const double step = 1e-3 * std::hypot(u1 - u0, v1 - v0);
  const BRepAdaptor_Surface surface(f1);
  const gp_Pnt p = surface.Value(uv.X(), uv.Y());
  for (const double side : {1.0, -1.0}) {
    const gp_Pnt2d inside(uv.X() - side * step * d.Y(), uv.Y() + side * step * d.X());
    BRepClass_FaceClassifier classifier(f1, inside, 1e-9);
    if (classifier.State() != TopAbs_IN) continue;
    return gp_Vec(p, surface.Value(inside.X(), inside.Y())).Dot(n2) > 0.0;
  }
  return false;
}

// Points on the face's surface at the parameter centres of a few of its triangles.
std::vector<gp_Pnt> sample_points(const TopoDS_Face& face, int wanted) {
  std::vector<gp_Pnt> points;
  TopLoc_Location location;
  const Handle(Poly_Triangulation)& tri = BRep_Tool::Triangulation(face, location);
  if (tri.IsNull() || !tri->HasUVNodes() || tri->NbTriangles() == 0) return points;
  const BRepAdaptor_Surface surface(face);
  const int count = std::min(wanted, tri->NbTriangles());
  for (int i = 0; i < count; ++i) {
    int a = 0, b = 0, c = 0;
    tri->Triangle(1 + (i * tri->NbTriangles()) / count).Get(a, b, c);
    const gp_XY uv = (tri->UVNode(a).XY() + tri->UVNode(b).XY() + tri->UVNode(c).XY()) / 3.0;
    points.push_back(surface.Value(uv.X(), uv.Y()));
  }
  return points;
}

TopoDS_Compound compound_of(const std::vector<TopoDS_Face>& faces) {
  TopoDS_Compound compound;
  BRep_Builder builder;
  builder.MakeCompound(compound);
  for (const TopoDS_Face& face : faces) builder.Add(compound, face);
  return compound;
}

void distances_to(const std::vector<TopoDS_Face>& from, const std::vector<TopoDS_Face>& to,
                  std::vector<double>& out) {
  const TopoDS_Compound target = compound_of(to);
  for (const TopoDS_Face& face : from) {
    for (const gp_Pnt& p : sample_points(face, 6)) {
      BRepExtrema_DistShapeShape distance(BRepBuilderAPI_MakeVertex(p).Vertex(), target);
      if (distance.IsDone()) out.push_back(distance.Value());
    }
  }
}

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

SheetSolid analyse_sheet_solid(const TopoDS_Shape& solid, double thickness_hint) {
  SheetSolid out;
  TopTools_IndexedMapOfShape faces;
  TopExp::MapShapes(solid, TopAbs_FACE, faces);
  const int n = faces.Extent();
  std::vector<TopoDS_Face> oriented(n);  // faces as oriented in the solid
  for (TopExp_Explorer ex(solid, TopAbs_FACE); ex.More(); ex.Next()) {
    oriented[faces.FindIndex(ex.Current()) - 1] = TopoDS::Face(ex.Current());
  }
  std::vector<double> area(n);
  for (int i = 0; i < n; ++i) out.area_total += area[i] = face_area(oriented[i]);

  // Smooth regions: faces joined across edges where their normals agree (bends are
  // tangent to their flanges; walls and hole sides meet the sides at an angle).
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  TopTools_IndexedDataMapOfShapeListOfShape edge_faces;
  TopExp::MapShapesAndUniqueAncestors(solid, TopAbs_EDGE, TopAbs_FACE, edge_faces);
  const double smooth = std::cos(3.0 * M_PI / 180.0);
  std::vector<std::pair<int, int>> creases;
  for (int e = 1; e <= edge_faces.Extent(); ++e) {
    const TopoDS_Edge& edge = TopoDS::Edge(edge_faces.FindKey(e));
    const TopTools_ListOfShape& around = edge_faces.FindFromIndex(e);
    if (around.Extent() != 2 || BRep_Tool::Degenerated(edge)) continue;
    const TopoDS_Face& f1 = TopoDS::Face(around.First());
    const TopoDS_Face& f2 = TopoDS::Face(around.Last());
    gp_Vec n1, n2;
    if (!normal_on_edge(edge, f1, n1) || !normal_on_edge(edge, f2, n2)) continue;
    const int i1 = faces.FindIndex(f1) - 1, i2 = faces.FindIndex(f2) - 1;
    const bool tangent = n1.Dot(n2) > smooth;
    if (!tangent) creases.emplace_back(i1, i2);
    if (tangent || concave_edge(edge, f1, f2)) parent[find_root(parent, i1)] = find_root(parent, i2);
  }
  std::vector<double> region_area(n, 0.0);
  for (int i = 0; i < n; ++i) region_area[find_root(parent, i)] += area[i];
  std::vector<int> regions;
  for (int i = 0; i < n; ++i) {
    if (find_root(parent, i) == i) regions.push_back(i);
  }
  std::sort(regions.begin(), regions.end(), [&](int a, int b) { return region_area[a] > region_area[b]; });
  if (regions.size() < 2) {
    out.note = "a single smooth skin, no two opposite sides";
    return out;
  }
  for (int i = 0; i < n; ++i) {
    const int root = find_root(parent, i);
    if (root == regions[0]) out.side_a.push_back(oriented[i]);
    if (root == regions[1]) out.side_b.push_back(oriented[i]);
  }
  for (const auto& [i1, i2] : creases) {
    const int root = find_root(parent, i1);
    if (root != find_root(parent, i2)) continue;
    if (root == regions[0]) ++out.creases_a;
    if (root == regions[1]) ++out.creases_b;
  }
  out.area_a = region_area[regions[0]];
  out.area_b = region_area[regions[1]];

  std::vector<double> d;
  distances_to(out.side_a, out.side_b, d);
  distances_to(out.side_b, out.side_a, d);
  if (d.empty()) {
    out.note = "its sides could not be sampled";
    return out;
  }
  std::vector<double> sorted = d;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double t = thickness_hint > 0.0 ? thickness_hint : sorted[sorted.size() / 2];
  const double tolerance = std::max(0.02 * t, 1e-3);
  const auto close = std::count_if(d.begin(), d.end(), [&](double x) { return std::abs(x - t) <= tolerance; });
  out.thickness = t;
  char text[200];
  if (static_cast<double>(close) < 0.9 * static_cast<double>(d.size())) {
    std::snprintf(text, sizeof text, "its two largest smooth sides are not a constant %.4g mm apart (%d of %d samples)",
                  t, static_cast<int>(close), static_cast<int>(d.size()));
    out.note = text;
  } else if (t > 0.2 * std::sqrt(std::min(out.area_a, out.area_b))) {
    std::snprintf(text, sizeof text, "too thick for its size (%.4g mm apart on sides of %.4g mm^2)", t,
                  std::min(out.area_a, out.area_b));
    out.note = text;
  } else if (out.area_a + out.area_b < 0.6 * out.area_total) {
    out.note = "its two largest sides cover too little of its surface";
  } else {
    out.sheet = true;
  }
  return out;
}

SideChoice choose_side(const SheetSolid& solid, SolidSide side, double k) {
  SideChoice choice;
  if (side == SolidSide::outer || side == SolidSide::inner) {
    choice.faces = side == SolidSide::outer ? solid.side_a : solid.side_b;
    return choice;
  }
  const bool use_b = solid.creases_b < solid.creases_a;
  choice.faces = use_b ? solid.side_b : solid.side_a;
  choice.sharp_bends = use_b ? solid.creases_b : solid.creases_a;
  const double t = solid.thickness;

  // Per curved face of side a: the offset towards side b that puts it on its neutral layer.
  struct Bend {
    bool cylinder = false;
    double offset = 0.0;
    double area = 0.0;
    bool inner = false;
    double radius = 0.0;
    gp_Ax1 axis;
    double u_min = 0.0, sweep = 0.0;
    double profile = 0.0;  // sin^2 bulge amplitude (mm) when the common offset does not fit
  };
  const int n = static_cast<int>(choice.faces.size());
  std::vector<Bend> bends(n);
  std::vector<std::shared_ptr<BRepAdaptor_Surface>> surfaces(n);
  auto index = std::make_shared<TopTools_IndexedMapOfShape>();
  double vote_k = 0.0, vote_other = 0.0;
  for (int i = 0; i < n; ++i) {
    const TopoDS_Face& face = choice.faces[i];
    index->Add(face);
    surfaces[i] = std::make_shared<BRepAdaptor_Surface>(face);
    const BRepAdaptor_Surface& s = *surfaces[i];
    if (s.GetType() != GeomAbs_Cylinder && s.GetType() != GeomAbs_Cone) continue;
    double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
    BRepTools::UVBounds(face, u0, u1, v0, v1);
    gp_Pnt p;
    gp_Vec normal;
    if (!oriented_normal(s, face, 0.5 * (u0 + u1), 0.5 * (v0 + v1), p, normal)) continue;
    Bend& b = bends[i];
    b.axis = s.GetType() == GeomAbs_Cylinder ? s.Cylinder().Axis() : s.Cone().Axis();
    gp_Vec radial(b.axis.Location(), p);
    radial -= gp_Vec(b.axis.Direction()) * radial.Dot(gp_Vec(b.axis.Direction()));
    // The outward normal of the inner (concave) side points towards the axis.
    b.inner = normal.Dot(radial) < 0.0;
    b.offset = b.inner ? k * t : (1.0 - k) * t;
    b.area = face_area(face);
    (b.inner ? vote_k : vote_other) += b.area;
    if (s.GetType() == GeomAbs_Cylinder) {
      b.cylinder = true;
      b.radius = s.Cylinder().Radius();
      b.u_min = u0;
      b.sweep = u1 - u0;
    }
  }
  const bool any_bend = vote_k + vote_other > 0.0;
  const double offset = !any_bend ? 0.5 * t : vote_k >= vote_other ? k * t : (1.0 - k) * t;

  for (Bend& b : bends) {
    if (!b.cylinder || std::abs(b.offset - offset) < 1e-12 || b.sweep <= 0.0) continue;
    // Radius after the common offset, and the neutral radius the bend should develop to.
    const double r = b.inner ? b.radius + offset : b.radius - offset;
    const double neutral = b.inner ? b.radius + k * t : b.radius - t + k * t;
    const double target = b.sweep * neutral;
    const auto length = [&](double delta) {  // arc length of r + delta sin^2(pi phi / sweep)
      const int steps = 512;
      const double h = b.sweep / steps;
      double sum = 0.0;
      for (int j = 0; j <= steps; ++j) {
        const double phi = j * h, w = M_PI / b.sweep;
        const double rr = r + delta * std::pow(std::sin(w * phi), 2);
        const double dr = delta * w * std::sin(2.0 * w * phi);
        const double f = std::sqrt(rr * rr + dr * dr);
        sum += f * ((j == 0 || j == steps) ? 1.0 : (j % 2 == 1 ? 4.0 : 2.0));
      }
      return sum * h / 3.0;
    };
    double delta = 2.0 * (neutral - r);
    bool reached = false;
    for (int iteration = 0; iteration < 30; ++iteration) {
      const double f = length(delta) - target;
      if (std::abs(f) < 1e-9 * target) {
        reached = true;
        break;
      }
      const double h = 1e-6 * (1.0 + std::abs(delta));
      delta -= f / ((length(delta + h) - length(delta - h)) / (2.0 * h));
    }
    // A profile between fixed ends cannot be shorter than its chord: there Newton stalls.
    if (!reached || !std::isfinite(delta) || std::abs(delta) >= r) {
      ++choice.approximate_bends;
      delta = std::isfinite(delta) ? std::clamp(delta, -0.5 * r, 0.5 * r) : 0.0;
    }
    b.profile = delta;
    ++choice.adjusted_bends;
  }

  // One face's placement: offset along its normal, then the bend profile if it has one.
  const auto place = [surfaces, bends, offset](int i, const TopoDS_Face& face, const gp_Pnt2d& uv, const gp_Pnt& p) {
    gp_Pnt on;
    gp_Vec normal;
    if (!oriented_normal(*surfaces[i], face, uv.X(), uv.Y(), on, normal)) return p;
    const gp_Pnt q = p.Translated(-offset * normal);  // inwards, towards the other side
    const Bend& b = bends[i];
    if (b.profile == 0.0) return q;
    const gp_Vec axis(b.axis.Direction());
    const gp_Vec w(b.axis.Location(), q);
    const gp_Vec along = axis * w.Dot(axis);
    const gp_Vec radial = w - along;
    const double r = radial.Magnitude();
    if (r < 1e-12) return q;
    const double s = std::sin(M_PI * (uv.X() - b.u_min) / b.sweep);
    return b.axis.Location().Translated(along + radial * ((r + b.profile * s * s) / r));
  };
  choice.node_map = [index, surfaces, place, offset](const std::vector<NodeUse>& uses, const gp_Pnt& p) {
    std::vector<gp_Vec> normals;
    for (const NodeUse& use : uses) {
      const int i = index->FindIndex(*use.face) - 1;
      gp_Pnt on;
      gp_Vec normal;
      if (i >= 0 && oriented_normal(*surfaces[i], *use.face, use.uv.X(), use.uv.Y(), on, normal)) normals.push_back(normal);
    }
    const bool smooth = std::all_of(normals.begin(), normals.end(), [&](const gp_Vec& n) { return n.Dot(normals[0]) > 1.0 - 1e-9; });
    if (smooth) {
      const int i = index->FindIndex(*uses[0].face) - 1;
      return i < 0 ? p : place(i, *uses[0].face, uses[0].uv, p);
    }
    // On a sharp edge: the point `offset` inside every face meeting here (least squares).
    Eigen::Matrix3d a = 1e-9 * Eigen::Matrix3d::Identity();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (const gp_Vec& n : normals) {
      const Eigen::Vector3d e(n.X(), n.Y(), n.Z());
      a += e * e.transpose();
      rhs -= offset * e;
    }
    const Eigen::Vector3d y = a.ldlt().solve(rhs);
    return gp_Pnt(p.X() + y.x(), p.Y() + y.y(), p.Z() + y.z());
  };
  return choice;
}

}  // namespace blankflat::cad_detail
