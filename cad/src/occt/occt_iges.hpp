#pragma once
// Internal to cad/: the IGES reader, built as a module of its own (cad_iges) that the program
// loads only when it reads an IGES file. OpenCASCADE's IGES toolkit brings its Boolean
// operations with it, and binding them took a quarter of the start of every run, STEP parts'
// included.

#include <XSControl_Reader.hxx>
#include <memory>
#include <string>

namespace blankflat::cad_detail {

/// What the module gives: a reader and the checks and header fields that need IGES's types.
struct IgesModule {
  /// A new IGESControl_Reader; the caller owns it.
  XSControl_Reader* (*make_reader)();
  /// find_broken_iges_topology() of the model the reader has read: the first entity
  /// OpenCASCADE could not read without a fault, or B-rep entity (types 186, 514, 510, 508 and
  /// 504) whose reference to the next one down is missing or of the wrong type, or whose index
  /// into a list lies outside it, described in one line; or an empty string.
  std::string (*find_broken_topology)(XSControl_Reader& reader);
  /// The IGES version the global section's version flag names ("5.3 (version flag 11)").
  std::string (*version)(XSControl_Reader& reader);
  /// The length unit the global section names, else the one its unit flag stands for, said to
  /// be assumed.
  std::string (*unit)(XSControl_Reader& reader);
  /// Drops the references every entity holds through its directory entry and its property
  /// list. A damaged file can make entities refer to each other (or to themselves) there;
  /// OpenCASCADE's reference-counted entities never free such a cycle, so the model is
  /// released this way once its shape has been translated.
  void (*release_references)(XSControl_Reader& reader);
};

/// The module, loaded on first use (thread-safe). Throws Error when it cannot be loaded.
const IgesModule& iges_module();

}  // namespace blankflat::cad_detail

/// The module's one entry point, looked up by name once it is loaded.
extern "C" const blankflat::cad_detail::IgesModule* blankflat_iges_module();
