#include "occt_countersinks.hpp"

#include <BRepAdaptor_Curve.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepLib.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_MapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Iterator.hxx>
#include <TopoDS_Wire.hxx>
#include <cmath>
#include <optional>

#include "core/number_text.hpp"

namespace blankflat::cad_detail {

namespace {

// Lengths below this (mm) are one: CAD systems write a hole's circles to far better.
constexpr double kSame = 1e-3;
// Wall faces walked from one rim before the hole is taken for something else.
constexpr int kMostWallFaces = 32;

struct Axis {
  gp_Pnt location;
  gp_Dir direction;
  bool contains(const gp_Pnt& p) const {
    return gp_Vec(location, p).Crossed(gp_Vec(direction)).Magnitude() < kSame;
  }
  bool along(const gp_Dir& d) const { return std::abs(d.Dot(direction)) > 1.0 - 1e-9; }
};

// The radius of `edge` when it is a circle about `axis`; nothing for other curves.
std::optional<double> circle_radius(const TopoDS_Edge& edge, const Axis& axis) {
  if (BRep_Tool::Degenerated(edge)) return std::nullopt;
  const BRepAdaptor_Curve curve(edge);
  if (curve.GetType() != GeomAbs_Circle) return std::nullopt;
  const gp_Circ circle = curve.Circle();
  if (!axis.along(circle.Axis().Direction()) || !axis.contains(circle.Location()))
    return std::nullopt;
  return circle.Radius();
}

// Whether `edge` lies in a plane through `axis`: a line or circle along which a face of
// revolution about it is split (a cylinder's seam, a torus's meridian).
bool meridian(const TopoDS_Edge& edge, const Axis& axis) {
  const BRepAdaptor_Curve curve(edge);
  if (curve.GetType() == GeomAbs_Line) return true;
  if (curve.GetType() != GeomAbs_Circle) return false;
  const gp_Circ circle = curve.Circle();
  const gp_Dir normal = circle.Axis().Direction();
  return std::abs(normal.Dot(axis.direction)) < 1e-9 &&
         std::abs(gp_Vec(circle.Location(), axis.location).Dot(gp_Vec(normal))) < kSame;
}

// What the wall of one hole is: its circles' radii and its cone, if any.
struct Wall {
  double narrowest = INFINITY, widest = 0.0;
  double cone_angle_deg = 0.0;  // included angle of its first cone
  bool opens_on_a = false;      // its widest circle lies on side_a
  bool protrudes = false;       // it stands out of the sheet: a standoff's or boss's bore
  bool rounded = false;         // a torus in it: the rounded foot of a formed collar
  /// Faces of the face's own side that the wall runs through: a formed collar (an extruded
  /// hole), which the side meshes no more.
  std::vector<TopoDS_Face> collar;
};

// Walks the faces of a hole's wall from the rim `wire` of `face` and measures it; nothing when
// the wall is not a round hole on `axis` (its faces are not cylinders, cones, tori and annuli
// on that axis, or a curve of it is neither a circle about the axis nor a straight line). The
// wall runs through faces that are no side, and through the formed features (`features`) of
// either side, but a wall that meets another plain face of the face's own side is no hole
// (an emboss's top). `outward` is the face's outward normal and `thickness` the sheet's: a
// wall reaching beyond either side protrudes.
std::optional<Wall> measure_wall(const TopoDS_Wire& wire, const TopoDS_Face& face, const Axis& axis,
                                 const gp_Dir& outward, double thickness,
                                 const TopTools_IndexedDataMapOfShapeListOfShape& edge_faces,
                                 const TopTools_MapOfShape& sides,
                                 const TopTools_MapOfShape& side_a,
                                 const TopTools_MapOfShape& features) {
  std::vector<TopoDS_Face> wall;
  TopTools_MapOfShape seen;
  const bool on_a = side_a.Contains(face);
  bool closed = false;  // it met another plain face of the face's own side
  Wall out;
  const auto reach_across = [&](const TopoDS_Shape& edge, const TopoDS_Shape& from) {
    const int e = edge_faces.FindIndex(edge);
    if (e == 0) return;
    for (const TopoDS_Shape& other : edge_faces.FindFromIndex(e)) {
      if (other.IsSame(from) || other.IsSame(face)) continue;
      if (sides.Contains(other) && !features.Contains(other)) {
        closed = closed || side_a.Contains(other) == on_a;
        continue;
      }
      if (!seen.Add(other)) continue;
      wall.push_back(TopoDS::Face(other));
      if (sides.Contains(other) && side_a.Contains(other) == on_a)
        out.collar.push_back(TopoDS::Face(other));
    }
  };
  for (TopExp_Explorer ex(wire, TopAbs_EDGE); ex.More(); ex.Next())
    reach_across(ex.Current(), face);
  TopoDS_Edge widest;
  for (size_t i = 0; i < wall.size(); ++i) {
    if (static_cast<int>(wall.size()) > kMostWallFaces) return std::nullopt;
    const BRepAdaptor_Surface surface(wall[i], false);
    switch (surface.GetType()) {
      case GeomAbs_Cylinder: {
        const gp_Ax1 a = surface.Cylinder().Axis();
        if (!axis.along(a.Direction()) || !axis.contains(a.Location())) return std::nullopt;
        break;
      }
      case GeomAbs_Cone: {
        const gp_Cone cone = surface.Cone();
        if (!axis.along(cone.Axis().Direction()) || !axis.contains(cone.Apex()))
          return std::nullopt;
        if (out.cone_angle_deg == 0.0)
          out.cone_angle_deg = 2.0 * std::abs(cone.SemiAngle()) * 180.0 / M_PI;
        break;
      }
      case GeomAbs_Plane:  // a counterbore's floor
        if (!axis.along(surface.Plane().Axis().Direction())) return std::nullopt;
        break;
      case GeomAbs_Torus: {  // an extruded hole's rounded foot
        const gp_Ax1 a = surface.Torus().Axis();
        if (!axis.along(a.Direction()) || !axis.contains(a.Location())) return std::nullopt;
        out.rounded = true;
        break;
      }
      default:
        return std::nullopt;
    }
    // A copy: reaching across grows `wall`, which may move its faces.
    const TopoDS_Face here = wall[i];
    for (TopExp_Explorer ex(here, TopAbs_VERTEX); ex.More(); ex.Next()) {
      const double depth =
          gp_Vec(axis.location, BRep_Tool::Pnt(TopoDS::Vertex(ex.Current()))).Dot(gp_Vec(outward));
      out.protrudes = out.protrudes || depth > kSame || depth < -thickness - kSame;
    }
    for (TopExp_Explorer ex(here, TopAbs_EDGE); ex.More(); ex.Next()) {
      const TopoDS_Edge& edge = TopoDS::Edge(ex.Current());
      reach_across(edge, here);
      if (BRep_Tool::Degenerated(edge) || BRep_Tool::IsClosed(edge, here)) continue;
      const std::optional<double> r = circle_radius(edge, axis);
      if (!r) {
        if (meridian(edge, axis)) continue;  // splits a face of revolution
        return std::nullopt;
      }
      out.narrowest = std::min(out.narrowest, *r);
      if (*r > out.widest) {
        out.widest = *r;
        widest = edge;
      }
    }
  }
  if (closed || wall.empty() || out.widest - out.narrowest < kSame) return std::nullopt;
  for (const TopoDS_Shape& f : edge_faces.FindFromKey(widest))
    out.opens_on_a = out.opens_on_a || side_a.Contains(f);
  return out;
}

// Whether the faces reached from the rim `wire` of `face` without crossing a side (the walls of
// what stands on or is sunk into the face there) form a closed cap that never meets the other
// side: the foot of a boss or standoff, not a hole through the sheet. False when they reach the
// other side, or are too many to tell.
bool blind(const TopoDS_Wire& wire, const TopoDS_Face& face,
           const TopTools_IndexedDataMapOfShapeListOfShape& edge_faces,
           const TopTools_MapOfShape& own_side, const TopTools_MapOfShape& other_side) {
  std::vector<TopoDS_Shape> wall;
  TopTools_MapOfShape seen;
  bool through = false;
  const auto reach_across = [&](const TopoDS_Shape& edge, const TopoDS_Shape& from) {
    const int e = edge_faces.FindIndex(edge);
    if (e == 0) return;
    for (const TopoDS_Shape& other : edge_faces.FindFromIndex(e)) {
      if (other.IsSame(from)) continue;
      through = through || other_side.Contains(other);
      if (!own_side.Contains(other) && !other_side.Contains(other) && seen.Add(other))
        wall.push_back(other);
    }
  };
  for (TopExp_Explorer ex(wire, TopAbs_EDGE); ex.More(); ex.Next())
    reach_across(ex.Current(), face);
  for (size_t i = 0; i < wall.size() && !through; ++i) {
    if (static_cast<int>(wall.size()) > kMostWallFaces) return false;
    const TopoDS_Shape here = wall[i];  // a copy: reaching across grows `wall`
    for (TopExp_Explorer ex(here, TopAbs_EDGE); ex.More(); ex.Next())
      reach_across(ex.Current(), here);
  }
  return !wall.empty() && !through;
}

// The axis of a round hole `wire` in the plane `face`, and its radius: every edge a circle about
// one axis along the plane's normal.
std::optional<std::pair<Axis, double>> round_hole(const TopoDS_Wire& wire, const gp_Pln& plane) {
  std::optional<std::pair<Axis, double>> hole;
  for (TopExp_Explorer ex(wire, TopAbs_EDGE); ex.More(); ex.Next()) {
    const TopoDS_Edge& edge = TopoDS::Edge(ex.Current());
    if (BRep_Tool::Degenerated(edge)) continue;
    const BRepAdaptor_Curve curve(edge);
    if (curve.GetType() != GeomAbs_Circle) return std::nullopt;
    const gp_Circ circle = curve.Circle();
    if (!hole) {
      const Axis axis{circle.Location(), plane.Axis().Direction()};
      if (!axis.along(circle.Axis().Direction())) return std::nullopt;
      hole.emplace(axis, circle.Radius());
    }
    const std::optional<double> r = circle_radius(edge, hole->first);
    if (!r || std::abs(*r - hole->second) > kSame) return std::nullopt;
  }
  return hole;
}

// `face` with the wires `old_rims` replaced by `new_rims` (as explored from the face; a null
// wire drops its rim); a null face when the copy is invalid.
TopoDS_Face with_rims(const TopoDS_Face& face, const std::vector<TopoDS_Wire>& old_rims,
                      const std::vector<TopoDS_Wire>& new_rims) {
  TopoDS_Face copy = TopoDS::Face(face.EmptyCopied());
  BRep_Builder builder;  // adds each wire relative to the copy's orientation and location
  for (TopoDS_Iterator it(face); it.More(); it.Next()) {
    size_t k = 0;
    while (k < old_rims.size() && !old_rims[k].IsSame(it.Value())) ++k;
    if (k == old_rims.size()) {
      builder.Add(copy, it.Value());
    } else if (!new_rims[k].IsNull()) {
      builder.Add(copy, new_rims[k]);
    }
  }
  for (const TopoDS_Wire& rim : new_rims) {
    for (TopExp_Explorer ex(rim, TopAbs_EDGE); ex.More(); ex.Next())
      BRepLib::BuildPCurveForEdgeOnPlane(TopoDS::Edge(ex.Current()), copy);
  }
  return BRepCheck_Analyzer(copy).IsValid() ? copy : TopoDS_Face();
}

}  // namespace

NarrowedHoles cut_holes_at_narrowest(const TopoDS_Shape& solid, const SheetSolid& analysis,
                                     const std::vector<TopoDS_Face>& faces,
                                     const std::vector<int>& tags) {
  NarrowedHoles out;
  out.faces = faces;
  TopTools_IndexedDataMapOfShapeListOfShape edge_faces;
  TopExp::MapShapesAndUniqueAncestors(solid, TopAbs_EDGE, TopAbs_FACE, edge_faces);
  TopTools_MapOfShape sides, side_a, side_b, features;
  for (const TopoDS_Face& f : analysis.side_a) sides.Add(f), side_a.Add(f);
  for (const TopoDS_Face& f : analysis.side_b) sides.Add(f), side_b.Add(f);
  for (const TopoDS_Face& f : analysis.features) features.Add(f);
  for (size_t i = 0; i < faces.size(); ++i) {
    const TopoDS_Face& face = faces[i];
    const BRepAdaptor_Surface surface(face, false);
    if (surface.GetType() != GeomAbs_Plane || !sides.Contains(face)) continue;
    const TopoDS_Wire outer = BRepTools::OuterWire(face);
    // The surface's normal is XDir x YDir, against the axis in a left-handed placement.
    const gp_Ax3 placement = surface.Plane().Position();
    const gp_Dir plane_normal =
        placement.Direct() ? placement.Direction() : placement.Direction().Reversed();
    const gp_Dir outward =
        face.Orientation() == TopAbs_REVERSED ? plane_normal.Reversed() : plane_normal;
    std::vector<TopoDS_Wire> old_rims, new_rims;
    const bool on_a = side_a.Contains(face);
    int feet = 0, bores = 0;
    std::vector<double> extruded;  // the bores of the extruded holes, mm
    for (TopExp_Explorer ex(face, TopAbs_WIRE); ex.More(); ex.Next()) {
      const TopoDS_Wire& rim = TopoDS::Wire(ex.Current());
      if (rim.IsSame(outer)) continue;
      if (blind(rim, face, edge_faces, on_a ? side_a : side_b, on_a ? side_b : side_a)) {
        old_rims.push_back(rim);  // the sheet goes on under the boss
        new_rims.emplace_back();
        ++feet;
        continue;
      }
      const auto hole = round_hole(rim, surface.Plane());
      if (!hole) continue;
      const auto& [axis, radius] = *hole;
      const std::optional<Wall> wall = measure_wall(rim, face, axis, outward, analysis.thickness,
                                                    edge_faces, sides, side_a, features);
      if (!wall) continue;
      const gp_Pnt c = axis.location;
      const gp_Dir d = axis.direction;
      // An extruded hole's collar (standing out of the sheet on a rounded foot) is formed after
      // cutting: the side meshes it no more, and the hole is cut at the collar's bore, the
      // least a pilot hole can be. A standoff's bore is cut as the other side has it. Neither
      // is a second operation of the cutter's.
      if (!wall->collar.empty() || (wall->protrudes && wall->rounded)) {
        out.collars.insert(out.collars.end(), wall->collar.begin(), wall->collar.end());
        extruded.push_back(2.0 * wall->narrowest);
      } else if (wall->protrudes) {
        ++bores;
      } else {
        out.countersinks.push_back({.face = tags[i],
                                    .centre = {c.X(), c.Y(), c.Z()},
                                    .axis = {d.X(), d.Y(), d.Z()},
                                    .cut_diameter = 2.0 * wall->narrowest,
                                    .diameter = 2.0 * wall->widest,
                                    .angle_deg = wall->cone_angle_deg,
                                    .side = wall->opens_on_a ? "outer" : "inner"});
      }
      if (radius - wall->narrowest < kSame) continue;  // cut narrow on this side already
      // A hole runs clockwise seen from the face's outward side (material on its left).
      const TopoDS_Edge edge =
          BRepBuilderAPI_MakeEdge(gp_Circ(gp_Ax2(c, outward.Reversed()), wall->narrowest));
      old_rims.push_back(rim);
      new_rims.push_back(BRepBuilderAPI_MakeWire(edge).Wire());
    }
    if (old_rims.empty()) continue;
    const TopoDS_Face narrowed = with_rims(face, old_rims, new_rims);
    if (narrowed.IsNull()) {
      out.warnings.push_back(
          "face " + std::to_string(tags[i]) + " has " + std::to_string(old_rims.size()) +
          " countersunk or counterbored holes or boss feet that could not be cut at their "
          "narrowest section, so the blank has them at their widest: check them before cutting");
      continue;
    }
    out.faces[i] = narrowed;
    out.changed = true;
    if (!extruded.empty()) {
      const std::string diameters = number_text(extruded.front(), 4);
      out.warnings.push_back(
          "face " + std::to_string(tags[i]) + " carries " + std::to_string(extruded.size()) +
          (extruded.size() == 1 ? " extruded hole" : " extruded holes") +
          " (a collar formed after cutting): cut at the collar's bore, Ø" + diameters +
          " mm, the least its pilot hole can be; size the pilot hole for the forming tool");
    }
    if (bores > 0) {
      out.warnings.push_back("face " + std::to_string(tags[i]) + " carries " +
                             std::to_string(bores) +
                             (bores == 1 ? " standoff or boss" : " standoffs or bosses") +
                             " with a bore: the blank has " + (bores == 1 ? "its" : "their") +
                             " bore as the hole, as the other side does");
    }
    if (feet > 0) {
      out.warnings.push_back("face " + std::to_string(tags[i]) + " carries " +
                             std::to_string(feet) +
                             (feet == 1 ? " boss or standoff" : " bosses or standoffs") +
                             " with no hole through the sheet: the blank is whole under " +
                             (feet == 1 ? "it" : "them"));
    }
  }
  return out;
}

}  // namespace blankflat::cad_detail
