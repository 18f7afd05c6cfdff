#pragma once
// Internal to cad/: checks of the entities OpenCASCADE parsed from a STEP or IGES file, done
// before their translation into shapes. OpenCASCADE 7.6's readers store an entity reference of
// the wrong type (or a missing one) as a null handle, and its translators then dereference
// those handles without checking and crash. These checks find them first.

#include <IGESData_IGESModel.hxx>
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

/// The first entity of an IGES file that OpenCASCADE could not read without a fault, or B-rep
/// entity (types 186, 514, 510, 508 and 504) whose reference to the next one down is missing
/// or of the wrong type, or whose index into a list lies outside it, described in one line;
/// or an empty string.
std::string find_broken_iges_topology(const Handle(IGESData_IGESModel) & model);

/// Drops the references every entity of `model` holds through its directory entry and its
/// property list. A damaged file can make entities refer to each other (or to themselves)
/// there; OpenCASCADE's reference-counted entities never free such a cycle, so the model is
/// released this way once its shape has been translated.
void release_iges_references(const Handle(IGESData_IGESModel) & model);

}  // namespace blankflat::cad_detail
