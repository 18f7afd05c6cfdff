#pragma once
// Internal to cad/: recognising a sheet-metal solid (two opposite sides a constant thickness
// apart) and mapping one side onto the neutral layer.

#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>

#include <string>
#include <vector>

#include "cad/load_sheet.hpp"
#include "cad/occt_weld.hpp"

namespace blankflat::cad_detail {

struct SheetSolid {
  bool sheet = false;
  double thickness = 0.0;
  std::string note;  ///< why it is not a sheet
  std::vector<TopoDS_Face> side_a, side_b;  ///< side_a has the larger area
  double area_a = 0.0, area_b = 0.0, area_total = 0.0;
  int creases_a = 0, creases_b = 0;  ///< sharp (non-tangent) edges inside each side
};

/// Splits the faces of `solid` into regions joined across tangent edges and across concave
/// edges (the inner corner of a bend without radius; walls and hole sides always meet a side
/// at a convex edge), takes the two largest as the sides and checks that every sampled point of each lies `thickness` from the
/// other (measured when thickness_hint is 0). The solid must be tessellated already (samples
/// are taken at triangle centres on the surface).
SheetSolid analyse_sheet_solid(const TopoDS_Shape& solid, double thickness_hint);

/// The faces to tessellate for `side` and how to move their nodes: the side itself for inner
/// and outer; for neutral, the side with fewer sharp edges, offset towards the other so that
/// every cylindrical or conical bend lies k*t from its inner side. Bends that disagree with
/// the common offset (bends turning the other way when k != 0.5) keep their angle and get a
/// profile of the neutral arc length instead, so the developed width of every bend is
/// theta (R + k t) - as long as that length exceeds the bend's chord (k >= 0.5, or small
/// changes); shorter ones are counted as approximate. Vertices on a sharp edge move to the point at the offset from both faces.
struct SideChoice {
  std::vector<TopoDS_Face> faces;
  NodeMap node_map;  ///< empty for inner and outer
  int adjusted_bends = 0;
  int approximate_bends = 0;  ///< adjusted bends whose neutral length cannot be reached that way
  int sharp_bends = 0;  ///< sharp edges inside the offset side: no bend arc is developed there
};
SideChoice choose_side(const SheetSolid& solid, SolidSide side, double k_factor);

}  // namespace blankflat::cad_detail
