#include "occt_sheet_solid.hpp"

#include <BRepAdaptor_Curve.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepExtrema_ExtPC.hxx>
#include <BRepLProp_SLProps.hxx>
#include <BRepTools.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <Eigen/Core>
#include <Extrema_ExtPS.hxx>
#include <GCPnts_AbscissaPoint.hxx>
#include <Geom2d_Curve.hxx>
#include <Poly_Triangulation.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Vertex.hxx>
#include <TopoDS_Wire.hxx>
#include <algorithm>
#include <cmath>
#include <functional>
#include <gp_Cone.hxx>
#include <gp_Cylinder.hxx>
#include <gp_Lin.hxx>
#include <gp_Pln.hxx>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>

#include "cad/k_factor.hpp"
#include "core/union_find.hpp"
#include "occt_shapes.hpp"

namespace blankflat::cad_detail {

namespace {

// Outward normal of `face` (as oriented in its solid) at surface parameters (u, v).
bool oriented_normal(const BRepAdaptor_Surface& surface, const TopoDS_Face& face, double u,
                     double v, gp_Pnt& point, gp_Vec& normal) {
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
  return oriented_normal(BRepAdaptor_Surface(face, false), face, uv.X(), uv.Y(), point, normal);
}

// The step off an edge into `face` that concave_edge() takes, in the face's parameters: a
// thousandth of the diagonal of its parameter bounds.
double step_into(const TopoDS_Face& face) {
  double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
  BRepTools::UVBounds(face, u0, u1, v0, v1);
  return 1e-3 * std::hypot(u1 - u0, v1 - v0);
}

// Whether the material angle at the edge between f1 and f2 exceeds 180 degrees (an inner
// corner): a point just inside f1 (`step` off the edge, step_into(f1), inside f1's `domain`)
// lies above f2's tangent plane.
bool concave_edge(const TopoDS_Edge& edge, const TopoDS_Face& f1, const TopoDS_Face& f2,
                  double step, const BRepTopAdaptor_FClass2d& domain) {
  double first = 0.0, last = 0.0;
  const Handle(Geom2d_Curve) pcurve = BRep_Tool::CurveOnSurface(edge, f1, first, last);
  gp_Vec n2;
  if (pcurve.IsNull() || !normal_on_edge(edge, f2, n2)) return false;
  gp_Pnt2d uv;
  gp_Vec2d d;
  pcurve->D1(0.5 * (first + last), uv, d);
  if (d.Magnitude() < 1e-12) return false;
  d.Normalize();
  const BRepAdaptor_Surface surface(f1, false);
  const gp_Pnt p = surface.Value(uv.X(), uv.Y());
  for (const double side : {1.0, -1.0}) {
    const gp_Pnt2d inside(uv.X() - side * step * d.Y(), uv.Y() + side * step * d.X());
    if (domain.Perform(inside) != TopAbs_IN) continue;
    return gp_Vec(p, surface.Value(inside.X(), inside.Y())).Dot(n2) > 0.0;
  }
  return false;
}

// `wanted` points of the face's surface spread over it: the centres of the cells of a grid over
// its parameter bounds that lie inside its domain, the grid refined until enough do, then every
// so many of them. No tessellation is needed (meshing a solid for its samples took a tenth of a
// 1300-edge bracket's process).
std::vector<gp_Pnt> sample_points(const TopoDS_Face& face, int wanted) {
  std::vector<gp_Pnt> points;
  double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
  BRepTools::UVBounds(face, u0, u1, v0, v1);
  if (!(u1 > u0 && v1 > v0)) return points;
  const BRepTopAdaptor_FClass2d domain(face, BRep_Tool::Tolerance(face));
  std::vector<gp_Pnt2d> inside;
  // Up to 64 x 64 cells: a strip, or a ring with little inside its box.
  for (int n = 4; n <= 64 && static_cast<int>(inside.size()) < wanted; n *= 2) {
    inside.clear();
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const gp_Pnt2d uv(u0 + (i + 0.5) * (u1 - u0) / n, v0 + (j + 0.5) * (v1 - v0) / n);
        if (domain.Perform(uv) == TopAbs_IN) inside.push_back(uv);
      }
    }
  }
  if (inside.empty()) return points;
  const BRepAdaptor_Surface surface(face, false);
  const size_t count = std::min(static_cast<size_t>(wanted), inside.size());
  for (size_t k = 0; k < count; ++k) {
    const gp_Pnt2d& uv = inside[(2 * k + 1) * inside.size() / (2 * count)];
    points.push_back(surface.Value(uv.X(), uv.Y()));
  }
  return points;
}

// A point of one side and its distance to the other side, standing for `weight` mm^2 of its
// face.
struct SideSample {
  double distance = 0.0, weight = 0.0;
  int face = 0;  // index into the side's faces
};

// The distance from a point to a face, as BRepExtrema_DistShapeShape measures it (the nearest
// of the extrema to the face's surface inside it, to its edges' curves and to its vertices), with
// everything set up once for the face instead of once for every point: the extrema's grid over
// the surface, and a classifier of the face's domain. BRepExtrema_ExtPF classifies each extremum
// by intersecting its boundary's pcurves anew, most of the time a threaded screw's analysis took.
class DistanceToFace {
 public:
  explicit DistanceToFace(const TopoDS_Face& face)
      : surface_(face, false), inside_(face, BRep_Tool::Tolerance(face)) {
    if (surface_.GetType() != GeomAbs_OtherSurface) {
      double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
      BRepTools::UVBounds(face, u0, u1, v0, v1);
      const double tolerance = BRep_Tool::Tolerance(face);
      // Minima only: the nearest point inside the face is a minimum of the distance to its
      // surface or lies on its boundary, which the edges and corners below measure.
      to_surface_.SetFlag(Extrema_ExtFlag_MIN);
      to_surface_.Initialize(surface_, u0, u1, v0, v1, tolerance, tolerance);
      has_surface_ = true;
    }
    TopTools_IndexedMapOfShape edges, vertices;
    TopExp::MapShapes(face, TopAbs_EDGE, edges);
    TopExp::MapShapes(face, TopAbs_VERTEX, vertices);
    for (int i = 1; i <= edges.Extent(); ++i) {
      const TopoDS_Edge& edge = TopoDS::Edge(edges.FindKey(i));
      if (BRep_Tool::Degenerated(edge)) continue;
      to_edges_.emplace_back(std::make_unique<BRepExtrema_ExtPC>());
      to_edges_.back()->Initialize(edge);
    }
    for (int i = 1; i <= vertices.Extent(); ++i)
      corners_.push_back(BRep_Tool::Pnt(TopoDS::Vertex(vertices.FindKey(i))));
  }

  double operator()(const gp_Pnt& p) {
    double best = std::numeric_limits<double>::infinity();
    if (has_surface_) {
      to_surface_.Perform(p);
      for (int i = 1; to_surface_.IsDone() && i <= to_surface_.NbExt(); ++i) {
        double u = 0, v = 0;
        to_surface_.Point(i).Parameter(u, v);
        const TopAbs_State state = inside_.Perform(gp_Pnt2d(u, v));
        if (state == TopAbs_IN || state == TopAbs_ON)
          best = std::min(best, std::sqrt(to_surface_.SquareDistance(i)));
      }
    }
    const TopoDS_Vertex vertex = BRepBuilderAPI_MakeVertex(p).Vertex();
    for (const auto& to_edge : to_edges_) {
      to_edge->Perform(vertex);
      if (!to_edge->IsDone()) continue;
      for (int i = 1; i <= to_edge->NbExt(); ++i)
        best = std::min(best, std::sqrt(to_edge->SquareDistance(i)));
    }
    for (const gp_Pnt& corner : corners_) best = std::min(best, p.Distance(corner));
    return best;
  }

 private:
  BRepAdaptor_Surface surface_;  // to_surface_ keeps a pointer to it
  BRepTopAdaptor_FClass2d inside_;
  Extrema_ExtPS to_surface_;
  bool has_surface_ = false;
  std::vector<std::unique_ptr<BRepExtrema_ExtPC>> to_edges_;
  std::vector<gp_Pnt> corners_;
};

void distances_to(const std::vector<TopoDS_Face>& from, const std::vector<TopoDS_Face>& to,
                  const std::function<double(const TopoDS_Face&)>& area_of,
                  std::vector<SideSample>& out) {
  // The exact distance to the nearest face, found nearest box first: a face whose box lies
  // farther than the best distance so far cannot be nearer. Measuring against the whole side at
  // once made OpenCASCADE box every face of it again for every sample.
  std::vector<Bnd_Box> boxes(to.size());
  for (size_t g = 0; g < to.size(); ++g) BRepBndLib::Add(to[g], boxes[g]);
  std::vector<std::unique_ptr<DistanceToFace>> distance_to(to.size());  // set up when first met
  std::vector<std::pair<double, size_t>> order(to.size());
  for (size_t f = 0; f < from.size(); ++f) {
    const std::vector<gp_Pnt> points = sample_points(from[f], 6);
    const double weight =
        area_of(from[f]) / static_cast<double>(std::max<size_t>(points.size(), 1));
    for (const gp_Pnt& p : points) {
      for (size_t g = 0; g < to.size(); ++g)
        order[g] = {boxes[g].IsVoid() ? 0.0 : boxes[g].Distance(Bnd_Box(p, p)), g};
      std::sort(order.begin(), order.end());
      double best = std::numeric_limits<double>::infinity();
      for (const auto& [box_distance, g] : order) {
        if (box_distance > best) break;
        if (!distance_to[g]) distance_to[g] = std::make_unique<DistanceToFace>(to[g]);
        best = std::min(best, (*distance_to[g])(p));
      }
      if (std::isfinite(best)) out.push_back({best, weight, static_cast<int>(f)});
    }
  }
}

// The distance that the most area of the samples agrees with (the weighted mode): a sheet
// engineer's thickness, which formed features, bosses and hole sides cover too little of the
// sides to move.
double thickness_of_most_area(std::vector<SideSample> samples) {
  std::sort(samples.begin(), samples.end(),
            [](const SideSample& a, const SideSample& b) { return a.distance < b.distance; });
  double best = 0.0, best_weight = -1.0;
  size_t lo = 0, hi = 0;
  double weight = 0.0;
  for (size_t i = 0; i < samples.size(); ++i) {
    const double centre = samples[i].distance, tolerance = thickness_tolerance(centre);
    while (hi < samples.size() && samples[hi].distance <= centre + tolerance)
      weight += samples[hi++].weight;
    while (samples[lo].distance < centre - tolerance) weight -= samples[lo++].weight;
    if (weight > best_weight) {
      best_weight = weight;
      best = centre;
    }
  }
  // The weighted median of the samples that agree: a measured distance itself (a flat sheet's
  // exact thickness), whichever sample was the centre.
  double total = 0.0;
  for (const SideSample& s : samples) {
    if (std::abs(s.distance - best) <= thickness_tolerance(best)) total += s.weight;
  }
  double below = 0.0;
  for (const SideSample& s : samples) {
    if (std::abs(s.distance - best) > thickness_tolerance(best)) continue;
    below += s.weight;
    if (below >= 0.5 * total) return s.distance;
  }
  return best;
}

// The length of the face's longest edge, mm.
double longest_edge(const TopoDS_Face& face) {
  double longest = 0.0;
  for (TopExp_Explorer ex(face, TopAbs_EDGE); ex.More(); ex.Next()) {
    const TopoDS_Edge& edge = TopoDS::Edge(ex.Current());
    if (BRep_Tool::Degenerated(edge)) continue;
    longest = std::max(longest, GCPnts_AbscissaPoint::Length(BRepAdaptor_Curve(edge)));
  }
  return longest;
}

// Puts the outer side (convex at its bends) in side_a; defined with the bends' geometry below.
void put_outer_side_first(SheetSolid& solid);

}  // namespace

double thickness_tolerance(double t) { return std::max(0.02 * t, 1e-3); }

int SheetSolid::creases_on(bool b) const {
  return static_cast<int>(
      std::count_if(creases.begin(), creases.end(), [b](const Crease& c) { return c.on_b == b; }));
}

SheetSolid analyse_sheet_solid(const TopoDS_Shape& solid) {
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
  Bnd_Box box;
  BRepBndLib::Add(solid, box);
  out.size = box.IsVoid() ? 1.0 : std::sqrt(box.SquareExtent());

  // The edges between two faces: tangent ones (bends and their flanges) and sharp ones, of
  // which the concave ones may be the inner corner of a bend without radius.
  TopTools_IndexedDataMapOfShapeListOfShape edge_faces;
  TopExp::MapShapesAndUniqueAncestors(solid, TopAbs_EDGE, TopAbs_FACE, edge_faces);
  const double smooth = std::cos(3.0 * M_PI / 180.0);
  struct Join {
    TopoDS_Edge edge;
    int i1, i2;
    bool tangent, concave;
  };
  std::vector<Join> joins;
  // Each face's step is found once: its bounds take every one of its edges (a panel's plane
  // with a hundred holes asked them at each of its edges).
  std::vector<double> step(n, -1.0);
  const auto step_of = [&](int i) {
    if (step[i] < 0.0) step[i] = step_into(oriented[i]);
    return step[i];
  };
  // Each face's domain likewise, for each orientation it is met in: one BRepClass_FaceClassifier
  // per edge intersected the boundary's pcurves anew (a twentieth of a 1300-edge bracket's
  // process).
  std::vector<std::optional<BRepTopAdaptor_FClass2d>> domains(2 * static_cast<size_t>(n));
  const auto domain_of_face = [&](int i,
                                  const TopoDS_Face& face) -> const BRepTopAdaptor_FClass2d& {
    auto& domain = domains[2 * static_cast<size_t>(i) + (face.Orientation() == TopAbs_REVERSED)];
    if (!domain) domain.emplace(face, BRep_Tool::Tolerance(face));
    return *domain;
  };
  for (int e = 1; e <= edge_faces.Extent(); ++e) {
    const TopoDS_Edge& edge = TopoDS::Edge(edge_faces.FindKey(e));
    const TopTools_ListOfShape& around = edge_faces.FindFromIndex(e);
    if (around.Extent() != 2 || BRep_Tool::Degenerated(edge)) continue;
    const TopoDS_Face& f1 = TopoDS::Face(around.First());
    const TopoDS_Face& f2 = TopoDS::Face(around.Last());
    gp_Vec n1, n2;
    if (!normal_on_edge(edge, f1, n1) || !normal_on_edge(edge, f2, n2)) continue;
    const bool tangent = n1.Dot(n2) > smooth;
    const int i1 = faces.FindIndex(f1) - 1, i2 = faces.FindIndex(f2) - 1;
    joins.push_back({edge, i1, i2, tangent,
                     !tangent && concave_edge(edge, f1, f2, step_of(i1), domain_of_face(i1, f1))});
  }

  // Smooth regions: faces joined across tangent edges, and across concave ones except at the
  // foot of a wall (a sharp bend's flanges meet concavely too, but both lie the thickness from
  // the other side). The two largest are the sides. `wall` marks the faces known to lie mostly
  // off the thickness and to stand at least half of it high: the first grouping knows none,
  // and so lets a boss's or a wall's foot join its side.
  std::vector<int> side_of(n, -1);  // 0: side_a, 1: side_b
  const auto group = [&](const std::vector<char>& walls) {
    UnionFind regions_of(n);
    for (const Join& j : joins) {
      if (j.tangent || (j.concave && !walls[j.i1] && !walls[j.i2])) regions_of.unite(j.i1, j.i2);
    }
    std::vector<double> region_area(n, 0.0);
    for (int i = 0; i < n; ++i) region_area[regions_of.find(i)] += area[i];
    std::vector<int> regions;
    for (int i = 0; i < n; ++i) {
      if (regions_of.find(i) == i) regions.push_back(i);
    }
    std::sort(regions.begin(), regions.end(),
              [&](int a, int b) { return region_area[a] > region_area[b]; });
    out.side_a.clear();
    out.side_b.clear();
    out.creases.clear();
    std::fill(side_of.begin(), side_of.end(), -1);
    if (regions.size() < 2) return false;
    for (int i = 0; i < n; ++i) {
      const int root = regions_of.find(i);
      if (root == regions[0] || root == regions[1]) {
        side_of[i] = root == regions[0] ? 0 : 1;
        (root == regions[0] ? out.side_a : out.side_b).push_back(oriented[i]);
      }
    }
    for (const Join& j : joins) {
      const int root = regions_of.find(j.i1);
      if (j.tangent || root != regions_of.find(j.i2) || side_of[j.i1] < 0) continue;
      out.creases.push_back({j.edge, oriented[j.i1], oriented[j.i2], side_of[j.i1] == 1});
    }
    out.area_a = region_area[regions[0]];
    out.area_b = region_area[regions[1]];
    return true;
  };

  // The thickness: the distance between the sides that most of their area agrees with. A face
  // of a side most of whose area lies off it is a formed feature (an emboss, an extruded hole,
  // a boss): it belongs to the sheet, but is no flange or bend of it.
  double on_thickness = 0.0, sampled = 0.0;
  std::vector<char> off(n, 0);
  const auto measure = [&] {
    std::vector<SideSample> a_to_b, b_to_a;
    const auto area_of = [&](const TopoDS_Face& face) { return area[faces.FindIndex(face) - 1]; };
    distances_to(out.side_a, out.side_b, area_of, a_to_b);
    distances_to(out.side_b, out.side_a, area_of, b_to_a);
    std::vector<SideSample> all = a_to_b;
    all.insert(all.end(), b_to_a.begin(), b_to_a.end());
    if (all.empty()) return false;
    const double t = thickness_of_most_area(all);
    out.thickness = t;
    out.features.clear();
    std::fill(off.begin(), off.end(), 0);
    on_thickness = sampled = 0.0;
    const auto find_features = [&](const std::vector<SideSample>& samples,
                                   const std::vector<TopoDS_Face>& side) {
      std::vector<double> close(side.size(), 0.0), total(side.size(), 0.0);
      for (const SideSample& s : samples) {
        total[s.face] += s.weight;
        if (std::abs(s.distance - t) <= thickness_tolerance(t)) close[s.face] += s.weight;
      }
      for (size_t f = 0; f < side.size(); ++f) {
        on_thickness += close[f];
        sampled += total[f];
        if (total[f] > 0.0 && close[f] < 0.5 * total[f]) {
          out.features.push_back(side[f]);
          off[faces.FindIndex(side[f]) - 1] = 1;
        }
      }
    };
    find_features(a_to_b, out.side_a);
    find_features(b_to_a, out.side_b);
    return true;
  };

  // The sides grouped without the faces `walls` marks, and measured; why not, when they cannot.
  const auto sides_without = [&](const std::vector<char>& walls) -> std::optional<std::string> {
    if (!group(walls)) return "a single smooth skin, no two opposite sides";
    if (!measure()) return "its sides could not be sampled";
    return std::nullopt;
  };
  if (const auto why = sides_without(std::vector<char>(n, 0))) {
    out.note = *why;
    return out;
  }
  // Walls that joined a side only at a concave foot (bosses, standoffs, the edge faces of an
  // outline's inner corners, a bend's end cap) are no part of it: group again without them,
  // and measure anew. A face off the thickness but far lower than it (its area over its
  // longest edge) is a step in the skin, not a wall, and stays.
  std::vector<char> wall(n, 0);
  for (int i = 0; i < n; ++i) {
    wall[i] = off[i] && area[i] >= 0.5 * out.thickness * longest_edge(oriented[i]);
  }
  const bool walls_joined = std::any_of(joins.begin(), joins.end(), [&](const Join& j) {
    return j.concave && side_of[j.i1] >= 0 && wall[j.i1] != wall[j.i2];
  });
  if (walls_joined) {
    if (const auto why = sides_without(wall)) {
      out.note = *why;
      return out;
    }
  }
  const double t = out.thickness;
  char text[200];
  // A sheet's sides lie its thickness apart over most of their area; features and the rims of
  // holes take the rest.
  if (on_thickness < 0.75 * sampled) {
    std::snprintf(text, sizeof text,
                  "its two largest smooth sides are %.4g mm apart over only %.0f %% of their area",
                  t, 100.0 * on_thickness / sampled);
    out.note = text;
  } else if (t > 0.2 * std::sqrt(std::min(out.area_a, out.area_b))) {
    std::snprintf(text, sizeof text, "too thick for its size (%.4g mm apart on sides of %.4g mm^2)",
                  t, std::min(out.area_a, out.area_b));
    out.note = text;
  } else if (out.area_a + out.area_b < 0.6 * out.area_total) {
    out.note = "its two largest sides cover too little of its surface";
  } else {
    out.sheet = true;
    put_outer_side_first(out);
  }
  return out;
}

namespace {

// A cylinder or cone face: its axis, which side of it the material lies on, and its sweep.
struct Curved {
  bool cylinder = false;
  gp_Ax1 axis;
  gp_Pnt apex;              // cone
  double semi_angle = 0.0;  // cone, > 0
  gp_Pnt middle;            // the face's middle
  double radius = 0.0;      // distance of the face's middle from the axis
  double sweep = 0.0;       // angle about the axis, rad
  bool inner = false;       // concave side: the material lies away from the axis
};

std::optional<Curved> curved_face(const TopoDS_Face& face) {
  const BRepAdaptor_Surface s(face, false);
  if (s.GetType() != GeomAbs_Cylinder && s.GetType() != GeomAbs_Cone) return std::nullopt;
  double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
  BRepTools::UVBounds(face, u0, u1, v0, v1);
  gp_Pnt p;
  gp_Vec normal;
  if (!oriented_normal(s, face, 0.5 * (u0 + u1), 0.5 * (v0 + v1), p, normal)) return std::nullopt;
  Curved c;
  c.cylinder = s.GetType() == GeomAbs_Cylinder;
  c.axis = c.cylinder ? s.Cylinder().Axis() : s.Cone().Axis();
  if (!c.cylinder) {
    c.apex = s.Cone().Apex();
    c.semi_angle = std::abs(s.Cone().SemiAngle());
  }
  gp_Vec radial(c.axis.Location(), p);
  radial -= gp_Vec(c.axis.Direction()) * radial.Dot(gp_Vec(c.axis.Direction()));
  c.middle = p;
  c.radius = radial.Magnitude();
  c.inner = normal.Dot(radial) < 0.0;  // the outward normal of the concave side points at the axis
  c.sweep = u1 - u0;
  return c;
}

// The bend's inner radius is the concave side's curvature radius (a cone's across its
// generator); the convex side lies a thickness further out.
double inner_radius_of(const Curved& c, double thickness) {
  const double curvature_radius = c.cylinder ? c.radius : c.radius / std::cos(c.semi_angle);
  const double inner = c.inner ? curvature_radius : curvature_radius - thickness;
  // A micrometre is below any bend radius: what is left is rounding (8.9e-16 of an outer
  // radius t), and the bend is sharp.
  return inner < 1e-3 ? 0.0 : inner;
}

Eigen::Vector3d vec(const gp_XYZ& p) { return {p.X(), p.Y(), p.Z()}; }

// The chart of a curved face whose neutral layer lies `offset` from it (mm, positive away
// from the axis).
FaceChart chart_of(const Curved& c, int tag, double offset) {
  FaceChart chart;
  chart.face = tag;
  chart.direction = vec(c.axis.Direction().XYZ());
  if (c.cylinder) {
    chart.kind = FaceChart::Kind::cylinder;
    chart.origin = vec(c.axis.Location().XYZ());
    chart.radius = c.radius + offset;
  } else {
    chart.kind = FaceChart::Kind::cone;
    chart.origin = vec(c.apex.XYZ());
    if (chart.direction.dot(vec(c.middle.XYZ()) - chart.origin) < 0.0)
      chart.direction = -chart.direction;
    chart.sin_half_angle = std::sin(c.semi_angle);
    chart.cos_half_angle = std::cos(c.semi_angle);
    // Offsetting a cone by d along its normal moves its apex d cot(half-angle) along the slant.
    chart.slant_offset = offset * chart.cos_half_angle / chart.sin_half_angle;
  }
  return chart;
}

bool contains(const std::vector<TopoDS_Face>& faces, const TopoDS_Shape& face) {
  return std::any_of(faces.begin(), faces.end(),
                     [&](const TopoDS_Face& f) { return f.IsSame(face); });
}

// The face of `side` that is the outer face of the bend whose inner corner is `edge`: a
// cylinder whose axis is the edge.
const TopoDS_Face* outer_face_of(const TopoDS_Edge& edge, const std::vector<TopoDS_Face>& side,
                                 double thickness) {
  TopoDS_Vertex first, last;
  TopExp::Vertices(edge, first, last);
  if (first.IsNull() || last.IsNull()) return nullptr;
  const double tolerance = 1e-2 * thickness;
  for (const TopoDS_Face& face : side) {
    const std::optional<Curved> c = curved_face(face);
    if (!c || !c->cylinder || c->inner) continue;
    const gp_Lin axis(c->axis);
    if (axis.Distance(BRep_Tool::Pnt(first)) < tolerance &&
        axis.Distance(BRep_Tool::Pnt(last)) < tolerance)
      return &face;
  }
  return nullptr;
}

// How much more a side bends concavely than convexly: its concave bend faces less its convex
// ones (a sharp inner corner has no face, its outer side a convex one). Formed features are
// no bends.
int concavity(const std::vector<TopoDS_Face>& side, const std::vector<TopoDS_Face>& features) {
  int score = 0;
  for (const TopoDS_Face& face : side) {
    if (contains(features, face)) continue;
    if (const std::optional<Curved> c = curved_face(face)) score += c->inner ? 1 : -1;
  }
  return score;
}

void put_outer_side_first(SheetSolid& solid) {
  // The larger side is the outer one of a plain bent sheet, but formed features on the
  // inner side (bosses, extruded holes) can make it the larger; the bends decide.
  if (concavity(solid.side_a, solid.features) <= concavity(solid.side_b, solid.features)) return;
  std::swap(solid.side_a, solid.side_b);
  std::swap(solid.area_a, solid.area_b);
  for (Crease& crease : solid.creases) crease.on_b = !crease.on_b;
}

// "face 12 near (x, y, z) mm": where a user finds a formed feature, the middle of its tight box
// (the face may not be meshed yet, and a box of its surface's poles can lie far off it).
std::string describe_feature(const TopoDS_Face& face, int tag) {
  Bnd_Box box;
  BRepBndLib::AddOptimal(face, box, false, false);
  char text[120];
  if (box.IsVoid()) {
    std::snprintf(text, sizeof text, "face %d", tag);
  } else {
    const gp_Pnt centre =
        box.CornerMin().Translated(0.5 * gp_Vec(box.CornerMin(), box.CornerMax()));
    std::snprintf(text, sizeof text, "face %d near (%.1f, %.1f, %.1f) mm", tag, centre.X(),
                  centre.Y(), centre.Z());
  }
  return text;
}

// Whether `face` curves both ways somewhere (a torus, a sphere, a doubly curved B-spline): no
// flat shape fits it. Its principal curvatures are sampled over its parameter box; the smaller
// one below 1 / (10 m) is none.
bool doubly_curved(const TopoDS_Face& face) {
  const BRepAdaptor_Surface surface(face, false);
  const GeomAbs_SurfaceType type = surface.GetType();
  if (type == GeomAbs_Plane || type == GeomAbs_Cylinder || type == GeomAbs_Cone) return false;
  if (type == GeomAbs_Sphere || type == GeomAbs_Torus) return true;
  double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
  BRepTools::UVBounds(face, u0, u1, v0, v1);
  constexpr int kSamples = 5;
  constexpr double kNoCurvature = 1e-4;  // 1/mm
  BRepLProp_SLProps props(surface, 2, 1e-9);
  for (int i = 1; i <= kSamples; ++i) {
    for (int j = 1; j <= kSamples; ++j) {
      props.SetParameters(u0 + (u1 - u0) * i / (kSamples + 1), v0 + (v1 - v0) * j / (kSamples + 1));
      if (!props.IsCurvatureDefined()) continue;
      if (std::min(std::abs(props.MinCurvature()), std::abs(props.MaxCurvature())) > kNoCurvature)
        return true;
    }
  }
  return false;
}

// Whether the doubly curved `face` is a surface of revolution about the axis of `curved` (a
// sphere: about any line through its centre): a drawn corner's torus and its wall, an emboss's
// fillet and its side, are one revolved profile.
bool coaxial(const TopoDS_Face& face, const Curved& curved) {
  const BRepAdaptor_Surface surface(face, false);
  const gp_Lin axis(curved.axis);
  constexpr double kAngle = 1e-6, kDistance = 1e-4;  // rad, mm
  switch (surface.GetType()) {
    case GeomAbs_Sphere:
      return axis.Distance(surface.Sphere().Location()) < kDistance;
    case GeomAbs_Torus:
    case GeomAbs_SurfaceOfRevolution: {
      const gp_Ax1 other =
          surface.GetType() == GeomAbs_Torus ? surface.Torus().Axis() : surface.AxeOfRevolution();
      return other.IsParallel(curved.axis, kAngle) && axis.Distance(other.Location()) < kDistance;
    }
    default:
      return false;
  }
}

// For each edge of `faces`, the faces of `faces` it bounds.
TopTools_IndexedDataMapOfShapeListOfShape edge_faces(const std::vector<TopoDS_Face>& faces) {
  TopTools_IndexedDataMapOfShapeListOfShape map;
  for (const TopoDS_Face& face : faces) {
    for (TopExp_Explorer ex(face, TopAbs_EDGE); ex.More(); ex.Next()) {
      const int i = map.Add(ex.Current(), TopTools_ListOfShape());
      bool listed = false;
      for (const TopoDS_Shape& f : map(i)) listed = listed || f.IsSame(face);
      if (!listed) map(i).Append(face);
    }
  }
  return map;
}

}  // namespace

std::optional<double> bend_inner_radius(const TopoDS_Face& face, double thickness) {
  const std::optional<Curved> c = curved_face(face);
  if (!c) return std::nullopt;
  return inner_radius_of(*c, thickness);
}

std::vector<TopoDS_Face> side_faces(const SheetSolid& solid, SolidSide side) {
  if (side == SolidSide::outer) return solid.side_a;
  if (side == SolidSide::inner) return solid.side_b;
  return solid.creases_on(true) < solid.creases_on(false) ? solid.side_b : solid.side_a;
}

FormedFeatures formed_features(const SheetSolid& solid, const std::vector<TopoDS_Face>& faces) {
  FormedFeatures out;
  const TopTools_IndexedDataMapOfShapeListOfShape edges = edge_faces(faces);
  std::vector<char> formed(faces.size(), 0);
  TopTools_IndexedMapOfShape numbered;
  for (const TopoDS_Face& face : faces) numbered.Add(face);
  const auto index_of = [&](const TopoDS_Shape& face) { return numbered.FindIndex(face) - 1; };
  for (size_t i = 0; i < faces.size(); ++i)
    formed[i] = contains(solid.features, faces[i]) || doubly_curved(faces[i]);
  // A cylinder or cone that meets a doubly curved face revolved about its own axis is drawn
  // with it: a drawn corner's wall round its torus, an emboss's side. A straight bend that runs
  // into the torus is not: the torus turns about another axis.
  std::vector<char> curved_both_ways = formed;
  for (int e = 1; e <= edges.Extent(); ++e) {
    if (edges(e).Extent() != 2) continue;
    const int a = index_of(edges(e).First()), b = index_of(edges(e).Last());
    for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, a}}) {
      if (!curved_both_ways[from] || formed[to]) continue;
      if (const std::optional<Curved> c = curved_face(faces[to]); c && coaxial(faces[from], *c))
        formed[to] = 1;
    }
  }
  // Islands: the faces inside an inner wire of a plane of the side, reached across that wire
  // and joined to nothing but each other and it (no wall, no free edge: no hole, no lance), as
  // a form tool leaves them; one of them at least formed.
  for (size_t p = 0; p < faces.size(); ++p) {
    if (formed[p] || BRepAdaptor_Surface(faces[p], false).GetType() != GeomAbs_Plane) continue;
    const TopoDS_Wire outer = BRepTools::OuterWire(faces[p]);
    for (TopExp_Explorer wire(faces[p], TopAbs_WIRE); wire.More(); wire.Next()) {
      if (wire.Current().IsSame(outer)) continue;
      FormIsland island;
      island.base = faces[p];
      for (TopExp_Explorer ex(wire.Current(), TopAbs_EDGE); ex.More(); ex.Next()) {
        if (!BRep_Tool::Degenerated(TopoDS::Edge(ex.Current())))
          island.foot.push_back(TopoDS::Edge(ex.Current()));
      }
      const auto on_foot = [&](const TopoDS_Shape& edge) {
        return std::any_of(island.foot.begin(), island.foot.end(),
                           [&](const TopoDS_Edge& e) { return e.IsSame(edge); });
      };
      std::vector<char> in(faces.size(), 0);
      in[p] = 1;
      std::vector<int> stack = {static_cast<int>(p)};
      bool closed = true;
      while (closed && !stack.empty()) {
        const int f = stack.back();
        stack.pop_back();
        for (TopExp_Explorer ex(faces[f], TopAbs_EDGE); closed && ex.More(); ex.Next()) {
          const TopoDS_Edge& edge = TopoDS::Edge(ex.Current());
          if (BRep_Tool::Degenerated(edge) || (f == static_cast<int>(p) && !on_foot(edge)))
            continue;
          const TopTools_ListOfShape& by = edges.FindFromKey(edge);
          if (by.Extent() != 2) {
            closed = BRep_Tool::IsClosed(edge, faces[f]);  // a seam, else a wall or free edge
            continue;
          }
          for (const TopoDS_Shape& g : by) {
            const int i = index_of(g);
            if (i == static_cast<int>(p) && f != static_cast<int>(p) && !on_foot(edge))
              closed = false;  // it meets its base elsewhere than round its foot
            if (in[i]) continue;
            in[i] = 1;
            stack.push_back(i);
          }
        }
      }
      if (!closed) continue;
      bool any_formed = false;
      for (size_t i = 0; i < faces.size(); ++i) {
        if (!in[i] || i == p) continue;
        island.faces.push_back(faces[i]);
        any_formed = any_formed || formed[i];
      }
      if (!any_formed) continue;
      for (const TopoDS_Face& face : island.faces) formed[index_of(face)] = 1;
      out.islands.push_back(island);
    }
  }
  for (size_t i = 0; i < faces.size(); ++i)
    if (formed[i]) out.faces.push_back(faces[i]);
  return out;
}

void measure_island(FormIsland& island, double size) {
  // On a coarse mesh of its own faces, made here: islands are few, and only this needs one.
  mesh_for_analysis(compound_of(island.faces), size);
  Bnd_Box foot;
  for (const TopoDS_Edge& edge : island.foot) BRepBndLib::Add(edge, foot);
  island.centre = foot.CornerMin().Translated(0.5 * gp_Vec(foot.CornerMin(), foot.CornerMax()));
  const gp_Pln plane = BRepAdaptor_Surface(island.base, false).Plane();
  gp_Vec normal(plane.Axis().Direction());
  if (island.base.Orientation() == TopAbs_REVERSED) normal.Reverse();
  double out_most = 0.0, in_most = 0.0;
  for (const TopoDS_Face& face : island.faces) {
    TopLoc_Location where;
    const Handle(Poly_Triangulation) mesh = BRep_Tool::Triangulation(face, where);
    if (mesh.IsNull()) continue;
    for (int i = 1; i <= mesh->NbNodes(); ++i) {
      const gp_Pnt p = mesh->Node(i).Transformed(where.Transformation());
      const double d = gp_Vec(plane.Location(), p).Dot(normal);
      out_most = std::max(out_most, d);
      in_most = std::min(in_most, d);
    }
  }
  island.outward = out_most >= -in_most;
  island.height = island.outward ? out_most : -in_most;
}

Development develop_side(const SheetSolid& solid, double t, const std::vector<TopoDS_Face>& faces,
                         SolidSide side, const KFactorRule& rule, const TagOf& tag_of) {
  Development out;
  const bool neutral = side == SolidSide::neutral;
  const FormedFeatures formed = formed_features(solid, faces);
  out.islands = static_cast<int>(formed.islands.size());
  for (const TopoDS_Face& face : faces) {
    if (!contains(solid.side_a, face) && !contains(solid.side_b, face)) {
      ++out.walls;
      continue;
    }
    if (contains(formed.faces, face)) {
      out.features.push_back(describe_feature(face, tag_of(face)));
      FaceChart chart;
      chart.face = tag_of(face);
      chart.kind = FaceChart::Kind::meshed;
      chart.stiffness = kFormedStiffness;
      out.charts.push_back(chart);
      continue;
    }
    const std::optional<Curved> c = curved_face(face);
    if (!c) {
      if (BRepAdaptor_Surface(face, false).GetType() != GeomAbs_Plane) ++out.freeform;
      continue;
    }
    const double inner_radius = inner_radius_of(*c, t);
    // The outer face of a sharp bend is a cylinder of radius t: the bend is sharp all the same.
    const char* shape = inner_radius == 0.0 ? "sharp" : c->cylinder ? "cylinder" : "cone";
    if (!neutral) {
      // The face develops at its own radius: the inner one (K 0) or the inner one plus t (K 1).
      out.charts.push_back(chart_of(*c, tag_of(face), 0.0));
      out.bends.push_back(
          {tag_of(face), shape, inner_radius, c->sweep * 180.0 / M_PI, c->inner ? 0.0 : 1.0});
      continue;
    }
    const double k = k_factor_for(rule, inner_radius, t);
    out.charts.push_back(chart_of(*c, tag_of(face), c->inner ? k * t : -(1.0 - k) * t));
    out.bends.push_back({tag_of(face), shape, inner_radius, c->sweep * 180.0 / M_PI, k});
  }
  // A sharp inner corner is a bend too: on the neutral layer a strip of its bend allowance; on
  // the side that holds it, its own radius is 0, so K 0 and a strip of no width, which still
  // carries the bend's line.
  for (const Crease& crease : solid.creases) {
    if (!contains(faces, crease.f1) || !contains(faces, crease.f2)) continue;
    const TopoDS_Face* outer =
        concave_edge(crease.edge, crease.f1, crease.f2, step_into(crease.f1),
                     BRepTopAdaptor_FClass2d(crease.f1, BRep_Tool::Tolerance(crease.f1)))
            ? outer_face_of(crease.edge, crease.on_b ? solid.side_a : solid.side_b, t)
            : nullptr;
    gp_Vec n1, n2;
    if (outer == nullptr || !normal_on_edge(crease.edge, crease.f1, n1) ||
        !normal_on_edge(crease.edge, crease.f2, n2)) {
      ++out.sharp;
      continue;
    }
    const double angle = n1.Angle(n2);
    const double k = neutral ? k_factor_for(rule, 0.0, t) : 0.0;
    out.strips.push_back({tag_of(crease.f1), tag_of(crease.f2), tag_of(*outer), angle * k * t});
    out.bends.push_back({tag_of(*outer), "sharp", 0.0, angle * 180.0 / M_PI, k});
  }
  return out;
}

Development develop_surfaces(const std::vector<TopoDS_Face>& faces, const TagOf& tag_of) {
  Development out;
  for (const TopoDS_Face& face : faces) {
    if (const std::optional<Curved> c = curved_face(face)) {
      out.charts.push_back(chart_of(*c, tag_of(face), 0.0));
    } else if (BRepAdaptor_Surface(face, false).GetType() != GeomAbs_Plane) {
      ++out.freeform;
    }
  }
  return out;
}
}  // namespace blankflat::cad_detail
