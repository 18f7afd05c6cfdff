#pragma once
// Reading a STEP or IGES part and turning its sheet into one welded, tagged TriMesh (mm).

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "cad/k_factor.hpp"
#include "core/bend.hpp"
#include "core/countersink.hpp"
#include "core/form.hpp"
#include "core/trimesh.hpp"

namespace blankflat {

/// Which surface of a sheet-metal solid is developed.
enum class SolidSide {
  neutral,  ///< the layer k*t from the inner side of every bend (the default)
  inner,    ///< the concave side of the bends (where no bend tells, the smaller side)
  outer,    ///< the convex side of the bends (where no bend tells, the larger side)
};

/// What becomes of a formed feature standing inside one flat face of a sheet-metal solid (an
/// emboss, a bead: see FormFeature). Other formed faces (a drawn corner) are always stretched.
enum class FormHandling {
  stretch,  ///< flattened into its foot with the strain it needs, its foot drawn on FORMS
  outline,  ///< left out of the blank's mesh, its foot drawn on FORMS: formed after cutting
};

/// Options of load_sheet(); the defaults are the documented behaviour.
struct CadOptions {
  /// Faces to use, by the 0-based index describe() lists (the order of the file's face map).
  /// Empty: every face. Faces picked from a sheet-metal solid keep its thickness and develop
  /// like its `side`; faces of other solids are surfaces.
  std::vector<int> faces;
  /// Bodies to use, by the 0-based index describe() lists. Empty: every body, the solids that
  /// are no sheet metal left out (warned); a body named here that is no sheet is refused.
  std::vector<int> bodies;
  /// Bodies to use by product name, as the file gives it or with every character but letters,
  /// digits, '-', '_' and '.' made '_' (as CadPart::name), whatever the case of its letters:
  /// every instance of each is used as if `bodies` listed it. A name no product has is refused.
  std::vector<std::string> products;
  /// Sewing tolerance in mm: face boundaries closer than this are joined into one sheet.
  double sewing_tolerance = 0.01;
  /// Chordal deflection of the tessellation in mm. The one in effect is the larger of this and
  /// relative_deflection times the part's size (the square root of its surface area), so a
  /// 60 m fuselage does not turn into billions of triangles. 0.005 mm keeps the length error
  /// of a radius-50 mm cylinder at about 3e-5 (deflection / (3 R)).
  double chordal_deflection = 0.005;
  /// Lower bound of the chordal deflection as a fraction of the part's size.
  double relative_deflection = 5e-5;
  /// Angular deflection in radians: the largest angle between neighbouring normals of a
  /// triangle chain (small holes and fillets stay round).
  double angular_deflection = 0.1;
  /// Longest triangle edge in mm: edges are subdivided and faces re-triangulated (constrained
  /// Delaunay in their parameter plane) so flat regions still get enough elements for the
  /// FEM; curved faces also get the chord length the deflections allow at their sharpest
  /// curvature. Triangles on the boundary may keep edges up to about 1.2 times the limit.
  /// 0 picks 1/40 of the part's size (some thousands of triangles on a compact sheet), and
  /// where every face rests in an exact development (planes, and the cylinders and cones of
  /// bends) and those developments fit together flat, splits only the edges: the blank is then
  /// exact whatever the triangles' size, so interior points would only cost time. A negative
  /// value keeps BRepMesh's triangles as they are.
  double max_edge_length = 0.0;
  /// K-factor of each bend of a sheet-metal solid: its neutral layer lies K t from its inner
  /// side. Surfaces develop as they are, so it changes nothing there (a warning says so).
  KFactorRule k_factor;
  /// Sheet thickness in mm; 0 measures it on solids (surfaces then have none). A solid whose
  /// measured thickness differs from it by more than 2 % is refused with both figures.
  double thickness = 0.0;
  /// Which surface of a sheet-metal solid is developed.
  SolidSide side = SolidSide::neutral;
  /// What becomes of the formed features standing inside one flat face.
  FormHandling forms = FormHandling::stretch;
  /// Refuse loose (or picked) faces that sew into a closed surface, one with no free edge, at
  /// once: a closed surface has no flat blank unless edges are cut open in the sheet stage
  /// (SheetOptions::cut_edges), and meshing it first took seconds on a fuselage skin. False
  /// meshes it, for a caller that cuts.
  bool refuse_closed_surfaces = false;
  /// Let OpenCASCADE print its own messages to the console (silenced otherwise).
  bool verbose = false;
};

/// The sheet of one part, ready for the mesh stages.
struct CadSheet {
  /// Welded triangles in mm, consistently oriented: counter-clockwise seen from the inner side
  /// of a sheet-metal solid (the side of smaller area, the inside of a tray), seen from the
  /// CAD faces' normal side on surfaces; face_tags are CAD face indices (as in
  /// describe()); mesh edges on CAD edges (boundary and inner ones) carry edge_tags into
  /// curves, whose cad_edge is the edge's index from 0 in the file's edge map, as
  /// describe() lists them (of two file edges sewn into one, the lower). Cylinders and cones
  /// carry charts of their exact development (on a solid's neutral layer, their neutral
  /// radius), and a sharp bend of a solid is opened into a strip of triangles with a chart of
  /// its developed width.
  TriMesh mesh;
  /// Sheet thickness in mm: measured (or given and confirmed) on solids, the option's value on
  /// surfaces, 0 when a surface was given none.
  double thickness = 0.0;
  /// every curved or sharp bend of the sheet-metal solids developed through a side
  std::vector<SheetBend> bends;
  /// The countersunk and counterbored holes of the sheet-metal solids developed. The mesh has
  /// each at its narrowest section (what is cut), whichever side was developed.
  std::vector<Countersink> countersinks;
  /// The formed features of the sheet-metal solids developed that stand inside one flat face.
  std::vector<FormFeature> forms;
  /// File edges sewn into another: {its number, the number its mesh curves carry}, the lower
  /// of the two. --cut-edges may name either.
  std::vector<std::array<int, 2>> sewn_edges;
  int cad_faces = 0;                ///< faces in the file
  int faces_used = 0;               ///< faces tessellated into the mesh
  int solids = 0;                   ///< sheet-metal solids developed through one of their sides
  double chordal_deflection = 0.0;  ///< the deflection in effect (mm)
  double max_edge_length = 0.0;     ///< the edge length limit in effect (mm, 0 = none)
  double read_seconds = 0.0;        ///< reading and translating the file
  double tessellate_seconds = 0.0;  ///< choosing, sewing and meshing the faces
  /// Points inside the mesh whose triangles' angles add up to far from 360 degrees: where the
  /// tessellation folded over itself (or a cone's apex). Also told in `warnings`.
  int folded_points = 0;
  std::vector<std::string> warnings;  ///< things the user should know; the mesh is still usable
};

/// Reads the STEP (AP203/AP214/AP242) or IGES file at `path` (recognised by content), converts
/// it to mm, picks the sheet (all faces, options.faces, or the chosen side of each sheet-metal
/// solid), sews touching faces and tessellates them into one mesh welded along shared edges.
/// Throws blankflat::Error naming the file when it is missing, empty, not STEP/IGES,
/// unreadable, holds no surface, holds no solid that is a sheet and no surface (a block), names
/// faces or bodies that do not exist, names a body that is no sheet, or when OpenCASCADE fails
/// on it.
///
/// Process-wide state: OpenCASCADE keeps its readers' parameters and its message printers in
/// statics, so load_sheet (and describe()) hold one process-wide lock while they use
/// OpenCASCADE (calls from several threads run one at a time), set the readers' unit
/// parameter `xstep.cascade.unit` to MM, and detach the default messenger's printers for
/// that time so that OpenCASCADE prints nothing.
CadSheet load_sheet(const std::filesystem::path& path, const CadOptions& options = {});

}  // namespace blankflat
