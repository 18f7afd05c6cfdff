#pragma once
// Cheap checks of a CAD file's bytes, done before OpenCASCADE sees the file.

#include <filesystem>
#include <string>

namespace blankflat {

enum class CadFormat { unknown, step, iges };

/// STEP (an ISO 10303-21 header) or IGES (80-column records with a section letter in column
/// 73), judged by content, never by extension. Throws blankflat::Error when the file is
/// missing or cannot be read.
CadFormat detect_cad_format(const std::filesystem::path& path);

/// Looks for an instance of a STEP file's DATA section that refers to an instance the file
/// never defines (a truncated or hand-edited file). OpenCASCADE 7.6 dereferences such a
/// missing face bound without checking and crashes inside its reader, so load_sheet() and
/// describe() refuse these files before OpenCASCADE sees them. Returns a one-line
/// description of the first one found, or an empty string. Only scans text.
std::string find_step_dangling_reference(const std::filesystem::path& path);

}  // namespace blankflat
