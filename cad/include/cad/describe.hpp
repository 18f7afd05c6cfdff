#pragma once
// What is in a STEP or IGES file: bodies, shells, faces, free edges, sheet-metal solids.

#include <array>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace blankflat {

/// One face of the file, in the order of the file's face map (the indices CadOptions::faces
/// takes).
struct CadFaceInfo {
  int index = 0;
  int body = 0;         ///< index into CadInfo::bodies
  std::string surface;  ///< plane, cylinder, cone, sphere, torus, bezier, bspline,
                        ///< revolution, extrusion, offset, other
  double area = 0.0;    ///< mm^2
  int holes = 0;        ///< inner wires
  /// Each inner wire's edges (CadEdgeInfo::index), in the wire's order: a hole's outline in the
  /// CAD, to hold the blank's cut-out against.
  std::vector<std::vector<int>> hole_edges;
  bool valid = true;  ///< passes OpenCASCADE's BRepCheck
  /// What the face is in its body. In a sheet-metal solid: "side A" or "side B" (a face of
  /// one of the two sides, A the larger; flat or freeform), "bend" (a cylinder or cone of a
  /// side), "formed" (a face of a side that cannot lie flat: an emboss's, a drawn corner's, one
  /// off the thickness), "hole wall" (a face across the thickness on an inner wire of a side
  /// face: a hole's side) or "edge face" (any other face across the thickness). "not a sheet" in a
  /// solid that is not a sheet, "surface" in a shell or a loose face.
  std::string role;
  double radius_mm =
      0.0;           ///< bend: the bend's inner radius (the same for its inner and outer face)
  std::string side;  ///< side A, side B, bend and formed: "A" or "B"; else empty
};

/// One edge of the file, in the order of the file's edge map.
struct CadEdgeInfo {
  /// From 0, like faces and bodies, in the order of OpenCASCADE's TopExp::MapShapes(shape,
  /// TopAbs_EDGE): the number CadCurve::cad_edge carries and SheetOptions::cut_edges
  /// (--cut-edges) takes.
  int index = 0;
  std::string curve;       ///< line, circle or other
  double length = 0.0;     ///< mm; 0 for a degenerate edge
  std::vector<int> faces;  ///< the faces using it (CadFaceInfo::index)
  bool free =
      false;  ///< used by one face only, not a seam, not degenerate: on the sheet's boundary
  bool seam = false;        ///< closes a periodic face on itself (a cylinder's generatrix)
  bool degenerate = false;  ///< collapsed to a point (a cone's apex, a sphere's pole)
};

/// A body: a solid, or a shell or face that belongs to no solid.
struct CadBodyInfo {
  int index = 0;
  std::string kind;  ///< solid, shell or face
  int shells = 0;
  int faces = 0;
  int free_edges = 0;      ///< edges used by one face only (seams and degenerate edges excluded)
  bool closed = false;     ///< no free edge: a closed skin, which has no blank boundary
  double area = 0.0;       ///< mm^2
  bool sheet = false;      ///< a solid of constant thickness (two opposite sides)
  double thickness = 0.0;  ///< mm, when sheet
  std::string note;        ///< why a solid is not a sheet, or other remarks
  /// The product (STEP) the solid is of, as the file names it; empty when the file has none.
  std::string product;
  std::string material;  ///< the product's material, as the file names it; empty when none
  /// The first body that is another instance of the same product's solid (the same shape
  /// placed elsewhere); -1 when this is the first.
  int instance_of = -1;
};

/// Everything `blankflat info` prints.
struct CadInfo {
  std::filesystem::path file;
  std::string format;     ///< STEP or IGES
  std::string schema;     ///< STEP: the FILE_SCHEMA name (AP203/AP214/AP242); IGES: version
  std::string file_unit;  ///< length unit written in the file; all figures here are in mm
  int roots = 0;          ///< entities offered for translation
  int failed_roots = 0;   ///< of which OpenCASCADE could not translate
  std::vector<CadBodyInfo> bodies;
  std::vector<CadFaceInfo> faces;
  std::vector<CadEdgeInfo> edges;  ///< every edge, edges[i].index == i
  int free_edges = 0;
  std::array<double, 3> bbox_min{};  ///< mm
  std::array<double, 3> bbox_max{};  ///< mm
  std::vector<std::string> warnings;
};

/// Reads `path` like load_sheet() and describes it without tessellating the sheet. Throws
/// blankflat::Error for a missing, empty, non-STEP/IGES or unreadable file, naming it.
CadInfo describe(const std::filesystem::path& path, bool verbose = false);

/// JSON form of a description (keys as the field names).
void to_json(nlohmann::json& json, const CadInfo& info);

/// The description back from its JSON form. Throws nlohmann::json::exception when a key is
/// missing or of the wrong type.
void from_json(const nlohmann::json& json, CadInfo& info);

}  // namespace blankflat
