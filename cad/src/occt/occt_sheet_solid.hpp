#pragma once
// Internal to cad/: recognising a sheet-metal solid (two opposite sides a constant thickness
// apart), and how the faces of one of its sides, or loose faces, develop.

#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <functional>
#include <gp_Pnt.hxx>
#include <optional>
#include <string>
#include <vector>

#include "cad/load_sheet.hpp"
#include "welded_mesh_ops.hpp"

namespace blankflat::cad_detail {

/// A sharp (non-tangent) edge between two faces of one side.
struct Crease {
  TopoDS_Edge edge;
  TopoDS_Face f1, f2;  ///< as oriented in the solid
  bool on_b = false;   ///< on side_b, else side_a
};

struct SheetSolid {
  bool sheet = false;
  double thickness = 0.0;  ///< measured: the distance between the sides over most of their area
  std::string note;        ///< why it is not a sheet
  /// As oriented in the solid. side_a is the outer side: the one that bends convexly, or where
  /// the bends do not tell, the larger.
  std::vector<TopoDS_Face> side_a, side_b;
  double area_a = 0.0, area_b = 0.0, area_total = 0.0;
  double size = 0.0;  ///< the diagonal of the solid's bounding box, mm
  std::vector<Crease> creases;
  /// Faces of a side that lie mostly off the thickness from the other side: formed features
  /// (embosses, extruded holes, bosses). They develop as meshed, never as bends.
  std::vector<TopoDS_Face> features;
  int creases_on(bool b) const;
};

/// How far apart two thicknesses may be and still be one (mm): 2 % of `t`, at least 1 µm. Both
/// the sides' samples and a given thickness are held to it.
double thickness_tolerance(double t);

/// Splits the faces of `solid` into regions joined across tangent edges and across concave
/// edges (the inner corner of a bend without radius), takes the two largest as the sides, and
/// takes as the thickness the distance between them that most of their area agrees with; three
/// quarters of their area must lie that far apart. The faces that mostly do not are its formed
/// features. A wall that meets a side at a concave foot (a boss or standoff, an edge face at an
/// inner corner of the outline) joins it only there: the faces are grouped again with concave
/// edges joining only faces that lie the thickness apart from the other side, and measured
/// anew, so such walls are no part of either side. The samples are points of the exact
/// surfaces: the solid need not be tessellated.
SheetSolid analyse_sheet_solid(const TopoDS_Shape& solid);

/// The inner radius of the bend that `face` (a cylinder or cone of one side of a sheet
/// `thickness` thick, as oriented in its solid) belongs to: its own curvature radius if it is
/// the concave face, that minus the thickness if it is the convex one. Nothing for other
/// surfaces.
std::optional<double> bend_inner_radius(const TopoDS_Face& face, double thickness);

/// The faces to mesh for `side`: side_a (outer), side_b (inner), or for neutral the side with
/// fewer sharp edges, which then need the fewest strips.
std::vector<TopoDS_Face> side_faces(const SheetSolid& solid, SolidSide side);

/// Relative stiffness of a formed feature's triangles (FaceChart::stiffness): low enough that
/// the developable faces round it keep their exact development to about 1e-3 of its strain.
inline constexpr double kFormedStiffness = 1e-3;

/// A formed feature that stands inside one plane of the side, joined to it all round its foot
/// and to nothing else (an emboss, a bead, a drawn cup in a flange): a form tool can make it
/// after cutting.
struct FormIsland {
  std::vector<TopoDS_Face> faces;
  TopoDS_Face base;               ///< the plane it stands in
  std::vector<TopoDS_Edge> foot;  ///< the edges it shares with the base
  // Set by measure_island():
  gp_Pnt centre;        ///< the middle of the foot's bounding box
  double height = 0.0;  ///< how far its nodes, meshed as mesh_for_analysis() does, reach out of
                        ///< the base's plane, mm
  bool outward = true;  ///< it stands out on the side the base's outward normal points to
};

/// The faces of `faces` (one side of `solid`) that no flat shape fits, and the islands among
/// them. Formed are: the solid's features (off its thickness), faces curved both ways (a
/// torus, a sphere, a doubly curved B-spline), cylinders and cones that meet those along a
/// curve (a drawn corner's wall), and every face of an island.
struct FormedFeatures {
  std::vector<TopoDS_Face> faces;
  std::vector<FormIsland> islands;
};
FormedFeatures formed_features(const SheetSolid& solid, const std::vector<TopoDS_Face>& faces);

/// Sets `island`'s centre, height and outward side, measured on a mesh of its faces as
/// mesh_for_analysis() makes it for a solid `size` across (SheetSolid::size).
void measure_island(FormIsland& island, double size);

/// How a set of faces develops: the charts of its curved faces, its bends, and the sharp
/// bends to open into strips after meshing.
struct Development {
  std::vector<FaceChart> charts;
  std::vector<SheetBend> bends;
  std::vector<CreaseStrip> strips;
  int freeform = 0;  ///< curved faces that are neither cylinders nor cones: they rest as meshed
  int sharp = 0;     ///< sharp edges left sharp: no bend face on the other side stands for them
  int walls = 0;     ///< faces across the thickness (edges, hole sides): they rest as meshed
  int islands = 0;   ///< formed features standing inside one plane (see FormIsland)
  /// The formed faces (formed_features), each as "face N near (x, y, z) mm": they rest as
  /// meshed and soft (kFormedStiffness), so the flattening strains them as forming would and
  /// the developable faces round them keep their size.
  std::vector<std::string> features;
};

using TagOf = std::function<int(const TopoDS_Face&)>;

/// Development of `faces`, each a face of one of `solid`'s sides (others, the walls, rest as
/// meshed). For neutral, every cylinder and cone develops on its neutral radius R + K t at the
/// K the rule gives for its R / t, and every sharp inner corner inside `faces` whose other
/// side has the bend's outer face becomes a strip of width theta K t; for inner and outer,
/// every face develops as it is, and such a corner is a bend at K 0 (a strip of no width, which
/// carries its line). `thickness` is the sheet's (measured or given).
Development develop_side(const SheetSolid& solid, double thickness,
                         const std::vector<TopoDS_Face>& faces, SolidSide side,
                         const KFactorRule& rule, const TagOf& tag_of);

/// Development of loose faces: every cylinder and cone at its own radius.
Development develop_surfaces(const std::vector<TopoDS_Face>& faces, const TagOf& tag_of);

}  // namespace blankflat::cad_detail
