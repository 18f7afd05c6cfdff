#pragma once
// Internal to cad/: countersunk and counterbored holes of a sheet-metal solid, found from their
// walls, and the faces of a side with such holes cut at their narrowest section.

#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <string>
#include <vector>

#include "core/countersink.hpp"
#include "occt_sheet_solid.hpp"

namespace blankflat::cad_detail {

/// `faces` (faces of `solid`'s sides, as oriented in it) with every round hole whose wall
/// narrows through the sheet cut at its narrowest section, and those holes.
struct NarrowedHoles {
  /// `faces`, a plane face with a hole wider than its narrowest section replaced by a copy in
  /// which that hole is a circle of the narrowest section (and a boss's foot is no hole);
  /// unchanged faces are the same shapes.
  std::vector<TopoDS_Face> faces;
  bool changed = false;  ///< some face was replaced: the faces need meshing again
  /// One per hole, on whichever side it opens; `face` is tags[i] of the face it is in.
  std::vector<Countersink> countersinks;
  /// Faces of `faces` that are formed collars of extruded holes: not to be meshed.
  std::vector<TopoDS_Face> collars;
  std::vector<std::string> warnings;  ///< holes that could not be cut narrow, and why
};

/// A hole of a plane face of `faces` is round and narrows when the faces of its wall (the
/// faces reached from its rim without crossing a side) are cylinders, cones and annular planes
/// on one axis along the face's normal whose circles are not all of one radius; its narrowest
/// circle is what a laser cuts, the rest (a countersink's cone, a counterbore's step) a second
/// operation. An inner wire of a plane face whose wall never reaches the other side (the foot
/// of a boss or standoff standing on the face) has no section through the sheet at all: it is
/// dropped, so the blank is whole there, with a warning. A round hole whose wall runs through
/// formed features of the face's own side (tori, cylinders on the axis: the collar of an
/// extruded hole) is cut at its narrowest section, the collar's bore, and those faces are
/// `collars`, with a warning. Other holes stay as they are.
/// `analysis` is analyse_sheet_solid(solid).
NarrowedHoles cut_holes_at_narrowest(const TopoDS_Shape& solid, const SheetSolid& analysis,
                                     const std::vector<TopoDS_Face>& faces,
                                     const std::vector<int>& tags);

}  // namespace blankflat::cad_detail
