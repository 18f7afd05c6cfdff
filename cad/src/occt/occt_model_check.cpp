#include "occt_model_check.hpp"

#include <IGESData_ColorEntity.hxx>
#include <IGESData_IGESEntity.hxx>
#include <IGESData_LabelDisplayEntity.hxx>
#include <IGESData_LevelListEntity.hxx>
#include <IGESData_LineFontEntity.hxx>
#include <IGESData_TransfEntity.hxx>
#include <IGESData_ViewKindEntity.hxx>
#include <IGESSolid_EdgeList.hxx>
#include <IGESSolid_Face.hxx>
#include <IGESSolid_Loop.hxx>
#include <IGESSolid_ManifoldSolid.hxx>
#include <IGESSolid_Shell.hxx>
#include <IGESSolid_VertexList.hxx>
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

std::string missing(const std::string& what) { return what + " is missing or of the wrong type"; }

std::string nth(const char* what, int k) {
  return std::string("its ") + what + " " + std::to_string(k);
}

std::string iges_list_index(const char* what, int k, int index, int size) {
  return "edge " + std::to_string(k) + ": its " + what + " is number " + std::to_string(index) +
         " of a list of " + std::to_string(size);
}

// What is wrong with one IGES B-rep entity, or nothing.
std::optional<std::string> iges_fault(const Handle(IGESData_IGESEntity) & e) {
  if (const auto solid = as<IGESSolid_ManifoldSolid>(e)) {
    if (solid->Shell().IsNull()) return missing("its shell");
    for (int k = 1; k <= solid->NbVoidShells(); ++k) {
      if (solid->VoidShell(k).IsNull()) return missing(nth("void shell", k));
    }
  } else if (const auto shell = as<IGESSolid_Shell>(e)) {
    for (int k = 1; k <= shell->NbFaces(); ++k) {
      if (shell->Face(k).IsNull()) return missing(nth("face", k));
    }
  } else if (const auto face = as<IGESSolid_Face>(e)) {
    if (face->Surface().IsNull()) return missing("its surface");
    for (int k = 1; k <= face->NbLoops(); ++k) {
      if (face->Loop(k).IsNull()) return missing(nth("loop", k));
    }
  } else if (const auto loop = as<IGESSolid_Loop>(e)) {
    for (int k = 1; k <= loop->NbEdges(); ++k) {
      // Type 0: an edge of an edge list (504); type 1: a vertex of a vertex list (502).
      const Handle(IGESData_IGESEntity) edge = loop->Edge(k);
      const int index = loop->ListIndex(k);
      if (loop->EdgeType(k) == 0) {
        const auto list = as<IGESSolid_EdgeList>(edge);
        if (!list) return missing(nth("edge list", k));
        if (index < 1 || index > list->NbEdges())
          return iges_list_index("place in the edge list", k, index, list->NbEdges());
      } else {
        const auto list = as<IGESSolid_VertexList>(edge);
        if (!list) return missing(nth("vertex list", k));
        if (index < 1 || index > list->NbVertices())
          return iges_list_index("place in the vertex list", k, index, list->NbVertices());
      }
      for (int c = 1; c <= loop->NbParameterCurves(k); ++c) {
        if (loop->ParametricCurve(k, c).IsNull())
          return missing("parameter curve " + std::to_string(c) + " of its edge " +
                         std::to_string(k));
      }
    }
  } else if (const auto edges = as<IGESSolid_EdgeList>(e)) {
    for (int k = 1; k <= edges->NbEdges(); ++k) {
      if (edges->Curve(k).IsNull()) return missing("the curve of its edge " + std::to_string(k));
      const Handle(IGESSolid_VertexList) start = edges->StartVertexList(k),
                                         end = edges->EndVertexList(k);
      if (start.IsNull()) return missing("the start vertex list of its edge " + std::to_string(k));
      if (end.IsNull()) return missing("the end vertex list of its edge " + std::to_string(k));
      const int first = edges->StartVertexIndex(k), last = edges->EndVertexIndex(k);
      if (first < 1 || first > start->NbVertices())
        return iges_list_index("start vertex", k, first, start->NbVertices());
      if (last < 1 || last > end->NbVertices())
        return iges_list_index("end vertex", k, last, end->NbVertices());
    }
  }
  return std::nullopt;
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

// Makes ClearProperties(), which OpenCASCADE keeps protected, callable on any entity.
struct PropertyAccess : IGESData_IGESEntity {
  using IGESData_IGESEntity::ClearProperties;
};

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

std::string find_broken_iges_topology(const Handle(IGESData_IGESModel) & model) {
  for (int i = 1; i <= model->NbEntities(); ++i) {
    const Handle(IGESData_IGESEntity) entity = model->Entity(i);
    const auto label = [&] {
      return "entity " + std::to_string(entity->TypeNumber()) + " at directory line " +
             std::to_string(model->DNum(entity)) + ": ";
    };
    // Any fault OpenCASCADE records while reading an IGES entity (no parameter data, a
    // reference of the wrong type) leaves fields of it unset, and its translators do not check
    // them; the real parts read without a single one.
    const Handle(Interface_Check) check = model->Check(i, Standard_True);
    if (!check.IsNull() && check->NbFails() > 0) {
      std::string what = check->CFail(1, Standard_True);
      if (const size_t at = what.find(" Process continues."); at != std::string::npos)
        what.erase(at);
      while (!what.empty() && (what.back() == '.' || what.back() == ' ')) what.pop_back();
      return label() + "OpenCASCADE could not read it (" + what + ")";
    }
    if (const auto fault = iges_fault(entity)) return label() + *fault;
  }
  return {};
}

void release_iges_references(const Handle(IGESData_IGESModel) & model) {
  for (int i = 1; i <= model->NbEntities(); ++i) {
    const Handle(IGESData_IGESEntity) e = model->Entity(i);
    ((*e).*(&PropertyAccess::ClearProperties))();
    e->InitTransf(nullptr);
    e->InitView(nullptr);
    e->InitLineFont(nullptr);
    e->InitLevel(nullptr);
    e->InitColor(nullptr);
    e->InitMisc(nullptr, nullptr, e->LineWeightNumber());
  }
}

}  // namespace blankflat::cad_detail
