#pragma once
// The kinds of input file blankflat reads, told by their extension (in any case): the one list
// of the extensions known, for the readers, the command line and the batch's folder search.

#include <array>
#include <filesystem>
#include <string>
#include <string_view>

namespace blankflat {

/// Meshes, read by mesh/io.hpp.
inline constexpr std::array<std::string_view, 4> kMeshExtensions{".obj", ".off", ".stl", ".ply"};
/// CAD parts, STEP and IGES, read by cad/ (which then tells them apart by content).
inline constexpr std::array<std::string_view, 4> kCadExtensions{".step", ".stp", ".igs", ".iges"};

/// The file's extension in lower case, with its dot ("" for none).
std::string lower_extension(const std::filesystem::path& path);

/// Whether the extension is one of kMeshExtensions.
bool is_mesh_file(const std::filesystem::path& path);

/// Whether the extension is one of kCadExtensions.
bool is_cad_file(const std::filesystem::path& path);

/// The extensions as a reader's message lists them: ".obj, .off, .stl or .ply".
template <size_t N>
std::string extension_list(const std::array<std::string_view, N>& extensions) {
  std::string list;
  for (size_t i = 0; i < N; ++i) {
    if (i > 0) list += i + 1 == N ? " or " : ", ";
    list += extensions[i];
  }
  return list;
}

}  // namespace blankflat
