#pragma once
// Internal to cad/: reading a file into an OpenCASCADE shape, and the one place where
// OpenCASCADE failures become blankflat::Error.

#include <Standard_Failure.hxx>
#include <TopoDS_Shape.hxx>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "file_check.hpp"
#include "occt_products.hpp"

namespace blankflat::cad_detail {

/// Removes OpenCASCADE's console printers for its lifetime (unless verbose) and serialises
/// access to the readers' global parameters.
class OcctSession {
 public:
  explicit OcctSession(bool verbose);
  ~OcctSession();
  OcctSession(const OcctSession&) = delete;
  OcctSession& operator=(const OcctSession&) = delete;

 private:
  struct State;
  State* state_;
};

struct ReadShape {
  TopoDS_Shape shape;  ///< in mm
  CadFormat format = CadFormat::unknown;
  std::string schema;
  std::string file_unit;
  int roots = 0;
  int failed_roots = 0;
  std::vector<std::string> warnings;
  ProductMap products;  ///< STEP: the product of each part's solids; IGES: none
};

/// Reads a STEP or IGES file (by content) into one shape in mm. Throws Error naming the file.
/// Call inside an OcctSession.
ReadShape read_shape(const std::filesystem::path& path);

/// Runs `step`, turning OpenCASCADE exceptions into Error("<file>: OpenCASCADE failed while
/// <what>: <message>").
template <class Step>
auto guarded(const std::filesystem::path& path, const char* what, Step&& step) -> decltype(step()) {
  try {
    return step();
  } catch (const Standard_Failure& failure) {
    const char* message = failure.GetMessageString();
    throw Error(
        path.string() + ": OpenCASCADE failed while " + what + " (" +
        failure.DynamicType()->Name() +
        (message != nullptr && *message != '\0' ? std::string(": ") + message : std::string()) +
        "); the file may be damaged, try repairing or re-exporting it");
  }
}

}  // namespace blankflat::cad_detail
