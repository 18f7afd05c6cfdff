#pragma once
// Internal to cad/: whether two solids are the same part placed elsewhere.

#include <TopoDS_Shape.hxx>

namespace blankflat::cad_detail {

/// True when a rigid motion (a rotation and a translation, never a mirror) takes every vertex
/// of `a` to within `tolerance` mm of a vertex of `b` and the two have the same numbers of faces
/// and vertices, volume and principal moments of inertia. The motion is sought among the
/// ones that map `a`'s principal axes onto `b`'s, so a solid with two equal principal moments
/// (a round disc) may be found different from a turned copy: it is then counted apart, never
/// wrongly merged.
bool congruent(const TopoDS_Shape& a, const TopoDS_Shape& b, double tolerance);

}  // namespace blankflat::cad_detail
