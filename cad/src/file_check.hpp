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

/// detect_cad_format(), then the damage checks below for that format. Throws blankflat::Error
/// naming the file when it is missing, empty, neither STEP nor IGES, or damaged.
CadFormat check_cad_file(const std::filesystem::path& path);

/// Looks for an instance of a STEP file's DATA section that refers to an instance the file
/// never defines (a truncated or hand-edited file), then for a DATA section that runs to the
/// end of the file without its ENDSEC (inside a string that never closes), then for instances
/// that refer back to themselves through their references (an oriented edge whose edge is
/// itself). OpenCASCADE 7.6 dereferences such a missing face bound without checking, leaks
/// parts of the records it makes of a runaway string, and follows such a cycle until its
/// stack overflows, so load_sheet() and describe() refuse these files before OpenCASCADE sees
/// them. Returns a one-line description of the first one found, or an empty string. Only
/// scans text.
std::string find_step_broken_reference(const std::filesystem::path& path);

/// Looks for damage in an IGES file that OpenCASCADE 7.6 crashes on while reading or
/// translating it: a control character, a gap in the numbering of its directory or parameter
/// lines (lines lost or run together), a directory entry cut in half, an entity whose
/// parameters start outside the file, a parameter that is neither a number nor a string, a
/// B-spline curve or surface (126, 128) with fewer parameters than its indices and degrees call
/// for, a B-rep loop (508) with an edge that names no vertex or edge list, a B-rep face (510)
/// without loops, a line that is not 80 columns wide or has no section letter, and a composite
/// curve, curve on a surface or trimmed surface (102, 142, 144) that is a part of itself, which
/// OpenCASCADE never frees. Returns a one-line description of the first fault found, or an
/// empty string. Only scans text.
std::string find_iges_broken_structure(const std::filesystem::path& path);

}  // namespace blankflat
