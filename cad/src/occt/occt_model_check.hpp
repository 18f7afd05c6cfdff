#pragma once
// Internal to cad/: checks of the entities OpenCASCADE parsed from a STEP file, done before
// their translation into shapes (an IGES file's are in the IGES module, occt_iges.hpp).
// OpenCASCADE 7.6's readers store an entity reference of the wrong type (or a missing one) as a
// null handle, and its translators then dereference those handles without checking and crash. These
// checks find them first.

#include <StepData_StepModel.hxx>
#include <string>

namespace blankflat::cad_detail {

/// The first entity of a shape's definition (topology, geometry, representations) that has a
/// parameter OpenCASCADE could not read as the entity or list it must be, described in one
/// line ("#19 (EDGE_LOOP): parameter 1 (oriented_edge): Entity has illegal type"), or a
/// pcurve whose definitional representation does not start with a curve; or an empty string.
std::string find_unread_step_reference(const Handle(StepData_StepModel) & model);

/// How many placements of `model` (cartesian transformation operators in 3D) mirror what they
/// place: a negative scale, or three axes given that make a left-handed frame. OpenCASCADE 7.6
/// reads such a placement as a turn, so the instance comes out of its product's own hand.
int count_mirroring_step_placements(const Handle(StepData_StepModel) & model);

}  // namespace blankflat::cad_detail
