// A batch's inputs: files, folders and @lists expanded into parts, and their shards.

#include <algorithm>
#include <fstream>
#include <map>
#include <set>

#include "batch.hpp"
#include "core/error.hpp"
#include "mesh/file_kinds.hpp"

namespace blankflat::app {

namespace fs = std::filesystem;

namespace {

// The name a folder input contributes to its parts' keys; "." and "dir/" have no filename().
fs::path folder_name(const fs::path& folder) {
  fs::path name = fs::weakly_canonical(folder).filename();
  return name.empty() ? fs::path("root") : name;
}

// A part's output folder: its file name with the extension joined by '_' (part_step/), so
// the folder is not taken for a file and part.step beside part.igs keeps its own.
fs::path part_folder(const fs::path& relative) {
  std::string ext = relative.extension().string();
  if (!ext.empty()) ext[0] = '_';
  return relative.parent_path() / (relative.stem().string() + ext);
}

void add_input(const fs::path& input, const fs::path& base, std::vector<BatchPart>& parts);

void add_list(const fs::path& list, std::vector<BatchPart>& parts) {
  std::ifstream in(list);
  if (!in)
    throw Error("cannot read the list file '" + list.string() + "': check the path after '@'",
                ErrorCode::unreadable);
  std::string line;
  bool any = false;
  for (int number = 1; std::getline(in, line); ++number) {
    line.erase(0, line.find_first_not_of(" \t\r"));
    line.erase(line.find_last_not_of(" \t\r") + 1);
    if (line.empty() || line[0] == '#') continue;
    any = true;
    const fs::path entry =
        fs::path(line).is_absolute() ? fs::path(line) : list.parent_path() / line;
    std::error_code ec;
    if (!fs::exists(entry, ec)) {
      // One missing entry is one failed part, not a failed batch.
      // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "'" + std::string&&.
      std::string where = "'";
      where += list.string();
      where += "' line ";
      where += std::to_string(number);
      parts.push_back({entry, part_folder(entry.filename()), where});
      continue;
    }
    add_input(entry, {}, parts);
  }
  if (!any)
    throw Error("the list file '" + list.string() + "' names no parts: put one path per line",
                ErrorCode::unreadable);
}

void add_input(const fs::path& given, const fs::path& base, std::vector<BatchPart>& parts) {
  const fs::path input = given.is_absolute() || base.empty() ? given : base / given;
  if (!fs::exists(input)) {
    throw Error("batch input '" + input.string() + "' does not exist: check the path",
                ErrorCode::unreadable);
  }
  if (fs::is_directory(input)) {
    const fs::path name = folder_name(input);
    for (const auto& entry : fs::recursive_directory_iterator(input)) {
      if (entry.is_regular_file() && is_cad_file(entry.path())) {
        parts.push_back({entry.path(), name / part_folder(fs::relative(entry.path(), input)), {}});
      }
    }
    return;
  }
  parts.push_back({input, part_folder(input.filename()), {}});
}

}  // namespace

std::vector<BatchPart> collect_parts(const std::vector<std::string>& inputs) {
  std::vector<BatchPart> parts;
  for (const std::string& input : inputs) {
    if (!input.empty() && input[0] == '@') {
      add_list(input.substr(1), parts);
    } else {
      add_input(input, {}, parts);
    }
  }
  std::sort(parts.begin(), parts.end(),
            [](const BatchPart& a, const BatchPart& b) { return a.key < b.key; });
  std::vector<BatchPart> unique;
  std::set<fs::path> files;  // each file once, though a folder and a list both name it
  for (const BatchPart& part : parts) {
    std::error_code ec;
    if (part.missing_from.empty() && !files.insert(fs::weakly_canonical(part.input, ec)).second)
      continue;
    if (!unique.empty() && unique.back().key == part.key) {
      if (fs::equivalent(unique.back().input, part.input, ec)) continue;
      throw Error("batch inputs '" + unique.back().input.string() + "' and '" +
                      part.input.string() + "' would both write to '" + part.key.string() +
                      "': rename one or run them apart",
                  ErrorCode::bad_option);
    }
    unique.push_back(part);
  }
  if (unique.empty())
    throw Error("no STEP or IGES parts found in the batch inputs", ErrorCode::unreadable);
  return unique;
}

std::vector<BatchPart> shard_parts(const std::vector<BatchPart>& parts, int k, int n) {
  if (n < 1 || k < 1 || k > n) {
    throw Error("--shard " + std::to_string(k) + "/" + std::to_string(n) +
                    " is out of range: use K/N with 1 <= K <= N",
                ErrorCode::bad_option);
  }
  std::vector<BatchPart> slice;
  for (size_t i = static_cast<size_t>(k - 1); i < parts.size(); i += static_cast<size_t>(n)) {
    slice.push_back(parts[i]);
  }
  return slice;
}

}  // namespace blankflat::app
