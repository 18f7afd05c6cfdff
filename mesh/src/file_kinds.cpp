#include "mesh/file_kinds.hpp"

#include <algorithm>
#include <cctype>

namespace blankflat {

namespace {

template <size_t N>
bool listed(const std::array<std::string_view, N>& extensions, const std::string& ext) {
  return std::find(extensions.begin(), extensions.end(), ext) != extensions.end();
}

}  // namespace

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool is_mesh_file(const std::filesystem::path& path) {
  return listed(kMeshExtensions, lower_extension(path));
}

bool is_cad_file(const std::filesystem::path& path) {
  return listed(kCadExtensions, lower_extension(path));
}

}  // namespace blankflat
