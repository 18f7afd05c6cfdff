// The cad_iges module: OpenCASCADE's IGES reader and what needs its types, loaded by
// occt_read.cpp only when an IGES file is read (see occt_iges.hpp).

#include "occt_iges.hpp"

#include <IGESControl_Reader.hxx>
#include <IGESData_ColorEntity.hxx>
#include <IGESData_GlobalSection.hxx>
#include <IGESData_IGESEntity.hxx>
#include <IGESData_IGESModel.hxx>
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
#include <TCollection_HAsciiString.hxx>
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

// Makes ClearProperties(), which OpenCASCADE keeps protected, callable on any entity.
struct PropertyAccess : IGESData_IGESEntity {
  using IGESData_IGESEntity::ClearProperties;
};

// The IGES version a global section's version flag names (IGES 5.3, global parameter 23).
std::string iges_version(int flag) {
  static const char* const names[] = {
      "1.0", "ANSI Y14.26M-1981", "2.0", "3.0", "ASME/ANSI Y14.26M-1987",
      "4.0", "ASME Y14.26M-1989", "5.0", "5.1", "5.2",
      "5.3"};
  const std::string number = "version flag " + std::to_string(flag);
  return flag >= 1 && flag <= 11 ? std::string(names[flag - 1]) + " (" + number + ")" : number;
}

// The length unit of an IGES file: its unit name, else the one its unit flag stands for
// (global parameters 15 and 14), said to be assumed when the file names none.
std::string iges_unit(const IGESData_GlobalSection& global) {
  if (!global.UnitName().IsNull() && global.UnitName()->Length() > 0)
    return global.UnitName()->ToCString();
  static const char* const names[] = {"IN", "MM",  "",   "FT", "MI", "M",
                                      "KM", "MIL", "UM", "CM", "UIN"};
  const int flag = global.UnitFlag();
  const std::string unit = flag >= 1 && flag <= 11 ? names[flag - 1] : "";
  return (unit.empty() ? "an unknown unit" : unit) +
         " (assumed: the file names no unit, its unit flag is " + std::to_string(flag) + ")";
}

Handle(IGESData_IGESModel) model_of(XSControl_Reader& reader) {
  return static_cast<IGESControl_Reader&>(reader).IGESModel();
}

std::string find_broken_topology(XSControl_Reader& reader) {
  const Handle(IGESData_IGESModel) model = model_of(reader);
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

void release_references(XSControl_Reader& reader) {
  const Handle(IGESData_IGESModel) model = model_of(reader);
  if (model.IsNull()) return;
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

XSControl_Reader* make_reader() { return new IGESControl_Reader; }

std::string version(XSControl_Reader& reader) {
  return iges_version(model_of(reader)->GlobalSection().IGESVersion());
}

std::string unit(XSControl_Reader& reader) { return iges_unit(model_of(reader)->GlobalSection()); }

}  // namespace

}  // namespace blankflat::cad_detail

extern "C" const blankflat::cad_detail::IgesModule* blankflat_iges_module() {
  using namespace blankflat::cad_detail;
  static const IgesModule module{make_reader, find_broken_topology, version, unit,
                                 release_references};
  return &module;
}
