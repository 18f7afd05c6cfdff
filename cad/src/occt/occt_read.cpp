#include "occt_read.hpp"

#include <dlfcn.h>

#include <APIHeaderSection_MakeHeader.hxx>
#include <BRep_Builder.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_HArray1OfHAsciiString.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <STEPControl_Reader.hxx>
#include <StepData_StepModel.hxx>
#include <TColStd_SequenceOfAsciiString.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <memory>
#include <mutex>

#include "occt_iges.hpp"
#include "occt_model_check.hpp"
#include "occt_shapes.hpp"

namespace blankflat::cad_detail {

namespace fs = std::filesystem;

namespace {
std::recursive_mutex occt_mutex;  // the readers keep their parameters in process-wide statics

std::string schema_label(std::string name) {
  const auto has = [&name](const char* key) { return name.find(key) != std::string::npos; };
  std::string upper = name;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  std::string ap;
  if (upper.find("CONFIG_CONTROL_DESIGN") != std::string::npos)
    ap = "AP203";
  else if (upper.find("AUTOMOTIVE_DESIGN") != std::string::npos)
    ap = "AP214";
  else if (upper.find("AP242") != std::string::npos)
    ap = "AP242";
  else if (upper.find("AP203") != std::string::npos || has("ccd_"))
    ap = "AP203";
  return ap.empty() ? name : ap + " (" + name + ")";
}

std::string step_schema(STEPControl_Reader& reader) {
  APIHeaderSection_MakeHeader header(reader.StepModel());
  if (!header.HasFs() || header.NbSchemaIdentifiers() < 1) return {};
  const Handle(TCollection_HAsciiString) id = header.SchemaIdentifiersValue(1);
  return id.IsNull() ? std::string() : schema_label(id->ToCString());
}

std::string step_unit(STEPControl_Reader& reader) {
  TColStd_SequenceOfAsciiString lengths, angles, solid_angles;
  reader.FileUnits(lengths, angles, solid_angles);
  std::string units;
  for (int i = 1; i <= lengths.Length(); ++i) {
    const std::string unit = lengths.Value(i).ToCString();
    if (units.find(unit) == std::string::npos) units += (units.empty() ? "" : ", ") + unit;
  }
  return units;
}

// The translated shape of the roots transferred: the one shape, or a compound of them all.
// Built here rather than by OneShape(), which adds the null shapes of roots that translated
// to nothing to its compound and crashes there.
template <class Reader>
TopoDS_Shape translated_shape(Reader& reader) {
  TopoDS_Shape single;
  TopoDS_Compound all;
  BRep_Builder builder;
  builder.MakeCompound(all);
  int shapes = 0;
  for (int i = 1; i <= reader.NbShapes(); ++i) {
    const TopoDS_Shape shape = reader.Shape(i);
    if (shape.IsNull()) continue;
    builder.Add(all, shape);
    single = shape;
    ++shapes;
  }
  return shapes == 1 ? single : shapes == 0 ? TopoDS_Shape() : TopoDS_Shape(all);
}

// Counts the roots and transfers them one by one; returns translated_shape().
template <class Reader>
TopoDS_Shape transfer(Reader& reader, ReadShape& out) {
  out.roots = reader.NbRootsForTransfer();
  int done = 0;
  for (int i = 1; i <= out.roots; ++i) {
    if (reader.TransferOneRoot(i)) ++done;
  }
  out.failed_roots = out.roots - done;
  return translated_shape(reader);
}
}  // namespace

struct OcctSession::State {
  std::unique_lock<std::recursive_mutex> lock{occt_mutex};
  Message_SequenceOfPrinters removed;
};

OcctSession::OcctSession(bool verbose) : state_(new State) {
  if (verbose) return;
  Message_SequenceOfPrinters& printers = Message::DefaultMessenger()->ChangePrinters();
  state_->removed = printers;
  printers.Clear();
}

OcctSession::~OcctSession() {
  if (!state_->removed.IsEmpty()) {
    for (const Handle(Message_Printer) & printer : state_->removed) {
      Message::DefaultMessenger()->AddPrinter(printer);
    }
  }
  delete state_;
}

const IgesModule& iges_module() {
  static const IgesModule* const module = [] {
    void* handle = dlopen(BLANKFLAT_IGES_MODULE, RTLD_NOW | RTLD_LOCAL);
    const auto entry =
        handle == nullptr
            ? nullptr
            : reinterpret_cast<const IgesModule* (*)()>(dlsym(handle, "blankflat_iges_module"));
    return entry == nullptr ? nullptr : entry();
  }();
  if (module == nullptr) {
    throw Error(std::string("the IGES reader (") + BLANKFLAT_IGES_MODULE +
                    ") could not be loaded; build blankflat again, or convert the part to STEP",
                ErrorCode::unreadable);
  }
  return *module;
}

ReadShape read_shape(const fs::path& path) {
  ReadShape out;
  const std::string name = path.string();
  out.format = check_cad_file(path);

  TopoDS_Shape shape;
  if (out.format == CadFormat::step) {
    guarded(path, "reading the STEP file", [&] {
      STEPControl_Reader reader;
      // Every length comes back in mm whatever unit the file uses.
      Interface_Static::SetCVal("xstep.cascade.unit", "MM");
      if (reader.ReadFile(name.c_str()) != IFSelect_RetDone) {
        throw Error(name +
                        ": the STEP file could not be parsed (syntax errors); export it again "
                        "or check it with a STEP validator",
                    ErrorCode::damaged_file);
      }
      const std::string broken = find_unread_step_reference(reader.StepModel());
      if (!broken.empty()) {
        throw Error(
            name + ": damaged STEP file: " + broken + "; export it again from the CAD system",
            ErrorCode::damaged_file);
      }
      if (const int mirroring = count_mirroring_step_placements(reader.StepModel());
          mirroring > 0) {
        out.warnings.push_back(
            std::to_string(mirroring) +
            (mirroring == 1 ? " placement of the file mirrors" : " placements of the file mirror") +
            " what they place (opposite-hand instances); they are read turned, "
            "not mirrored, so those instances count as their product and get its blank: develop "
            "the opposite hand from a part of its own");
      }
      out.schema = step_schema(reader);
      out.file_unit = step_unit(reader);
      shape = transfer(reader, out);
      out.products = read_products(reader);
    });
  } else {
    const IgesModule& iges = iges_module();
    guarded(path, "reading the IGES file", [&] {
      const std::unique_ptr<XSControl_Reader> reader(iges.make_reader());
      // Frees the entities however this block is left (they may refer to each other in cycles).
      struct Release {
        const IgesModule& iges;
        XSControl_Reader& reader;
        ~Release() { iges.release_references(reader); }
      } release{iges, *reader};
      Interface_Static::SetCVal("xstep.cascade.unit", "MM");
      if (reader->ReadFile(name.c_str()) != IFSelect_RetDone) {
        throw Error(name + ": the IGES file could not be parsed; export it again",
                    ErrorCode::damaged_file);
      }
      const std::string broken = iges.find_broken_topology(*reader);
      if (!broken.empty()) {
        throw Error(
            name + ": damaged IGES file: " + broken + "; export it again from the CAD system",
            ErrorCode::damaged_file);
      }
      out.schema = iges.version(*reader);
      out.file_unit = iges.unit(*reader);
      shape = transfer(*reader, out);
    });
  }

  const auto failed_text = [&] {
    return std::to_string(out.failed_roots) + " of " + std::to_string(out.roots) +
           " entities could not be translated";
  };
  bool has_face = false;
  if (!shape.IsNull()) has_face = TopExp_Explorer(shape, TopAbs_FACE).More();
  if (!has_face) {
    if (out.roots == 0)
      throw Error(
          name + ": the file holds no geometry to translate; export the part's surfaces or solids",
          ErrorCode::unreadable);
    if (out.failed_roots > 0) {
      throw Error(name + ": OpenCASCADE could not translate the geometry (" + failed_text() +
                      "); try another export format or version from the CAD system",
                  ErrorCode::damaged_file);
    }
    throw Error(name +
                    ": the file holds no surface geometry (only curves or points); "
                    "export the part's surfaces or solids",
                ErrorCode::unreadable);
  }
  if (out.failed_roots > 0) out.warnings.push_back("partly translated: " + failed_text());
  guarded(path, "completing the plane faces' edge curves", [&] { store_plane_pcurves(shape); });
  out.shape = shape;
  return out;
}

}  // namespace blankflat::cad_detail
