#include "occt_model_check.hpp"

#include <Interface_Check.hxx>
#include <Standard_Type.hxx>
#include <StepGeom_CartesianTransformationOperator3d.hxx>
#include <StepGeom_Curve.hxx>
#include <StepGeom_Direction.hxx>
#include <StepGeom_Pcurve.hxx>
#include <StepRepr_DefinitionalRepresentation.hxx>
#include <StepRepr_HArray1OfRepresentationItem.hxx>
#include <algorithm>
#include <cstring>
#include <gp_XYZ.hxx>
#include <iterator>
#include <optional>

namespace blankflat::cad_detail {

namespace {

template <class T>
Handle(T) as(const Handle(Standard_Transient) & entity) {
  return Handle(T)::DownCast(entity);
}

// The STEP packages of the entities a shape's translation walks through (presentation and
// assignments are not read), and OpenCASCADE's messages (their untranslated templates) for a
// parameter it could not read as an entity or a list, or an entity whose parameters it did not
// read at all: in each case the field stays a null handle. Wrong strings, numbers, booleans and
// enumerations are read as defaults instead and do not count.
const char* const kTranslatedPackages[] = {"StepShape_", "StepGeom_", "StepRepr_", "StepBasic_"};

bool leaves_field_unset(const std::string& fail) {
  static const char* const kUnset[] = {"Entity has illegal type",
                                       "Unresolved reference",
                                       "not an Entity",
                                       "does not match SELECT clause",
                                       "not a LIST",
                                       "not a SubList",
                                       "SubList, not typed",
                                       "single, not typed",
                                       "illegal parameter type",
                                       "could not be read",
                                       "Count of Parameters is not",
                                       "A reference to another entity is unresolved"};
  if (fail.size() >= 6 && fail.compare(fail.size() - 6, 6, "absent") == 0) return true;
  return std::any_of(std::begin(kUnset), std::end(kUnset),
                     [&](const char* text) { return fail.find(text) != std::string::npos; });
}

}  // namespace

int count_mirroring_step_placements(const Handle(StepData_StepModel) & model) {
  int mirroring = 0;
  const auto vector_of = [](const Handle(StepGeom_Direction) & d) {
    gp_XYZ v(0, 0, 0);
    const int n = d.IsNull() || d->DirectionRatios().IsNull() ? 0 : d->NbDirectionRatios();
    for (int k = 1; k <= std::min(n, 3); ++k) v.SetCoord(k, d->DirectionRatiosValue(k));
    return v;
  };
  for (int i = 1; i <= model->NbEntities(); ++i) {
    const auto op = as<StepGeom_CartesianTransformationOperator3d>(model->Value(i));
    if (!op) continue;
    if (op->HasScale() && op->Scale() < 0.0) {
      ++mirroring;
      continue;
    }
    if (!op->HasAxis1() || !op->HasAxis2() || !op->HasAxis3()) continue;
    const gp_XYZ a1 = vector_of(op->Axis1()), a2 = vector_of(op->Axis2()),
                 a3 = vector_of(op->Axis3());
    if (a1.Crossed(a2).Dot(a3) < 0.0) ++mirroring;
  }
  return mirroring;
}

std::string find_unread_step_reference(const Handle(StepData_StepModel) & model) {
  for (int i = 1; i <= model->NbEntities(); ++i) {
    const Handle(Standard_Transient) entity = model->Value(i);
    const std::string type = entity->DynamicType()->Name();
    if (!std::any_of(std::begin(kTranslatedPackages), std::end(kTranslatedPackages),
                     [&](const char* package) { return type.rfind(package, 0) == 0; })) {
      continue;
    }
    // A solid-angle unit names how steradians are written; no shape translation reads it, so
    // a malformed one (as some writers make it) leaves nothing unset that the reader follows.
    if (type.find("SolidAngleUnit") != std::string::npos) continue;
    const auto label = [&] {  // built by appends: GCC 12 warns falsely (-Wrestrict) on "#" + ...
      std::string text = "#";
      text += std::to_string(model->IdentLabel(entity));
      text += " (";
      text += model->TypeName(entity);
      text += "): ";
      return text;
    };
    if (const auto pcurve = as<StepGeom_Pcurve>(entity)) {
      // Its curve is the first item of its definitional representation, which may hold any
      // representation item; OpenCASCADE takes that item as a 2D curve unchecked.
      const Handle(StepRepr_DefinitionalRepresentation) curve = pcurve->ReferenceToCurve();
      if (curve.IsNull() || curve->Items().IsNull() || curve->NbItems() < 1 ||
          !as<StepGeom_Curve>(curve->ItemsValue(1))) {
        return label() + "its definitional representation does not start with a curve";
      }
    }
    const Handle(Interface_Check) check = model->Check(i, Standard_True);
    if (check.IsNull()) continue;
    for (int k = 1; k <= check->NbFails(); ++k) {
      if (!leaves_field_unset(check->CFail(k, Standard_False))) continue;
      // "Parameter n0.1 (oriented_edge) : Entity has illegal type" -> "parameter 1 (oriented_edge):
      // ..."
      std::string what = check->CFail(k, Standard_True);
      for (const auto& [from, to] : {std::pair{"Parameter n0.", "parameter "}, {" : ", ": "}}) {
        if (const size_t at = what.find(from); at != std::string::npos)
          what.replace(at, std::strlen(from), to);
      }
      return label() + what;
    }
  }
  return {};
}

}  // namespace blankflat::cad_detail
