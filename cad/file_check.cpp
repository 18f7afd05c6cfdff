#include "cad/file_check.hpp"

#include <cctype>
#include <fstream>
#include <sstream>
#include <unordered_set>
#include <vector>

#include "mesh/error.hpp"

namespace blankflat {

namespace fs = std::filesystem;

namespace {

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open the file; check that it exists and is readable");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Skips white space and /* comments */ (STEP allows both before the header).
size_t skip_blank(const std::string& s, size_t i) {
  while (i < s.size()) {
    if (std::isspace(static_cast<unsigned char>(s[i]))) {
      ++i;
    } else if (s.compare(i, 2, "/*") == 0) {
      const size_t end = s.find("*/", i + 2);
      if (end == std::string::npos) return s.size();
      i = end + 2;
    } else {
      break;
    }
  }
  return i;
}

bool looks_like_step(const std::string& head) {
  size_t i = head.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  i = skip_blank(head, i);
  return head.compare(i, 12, "ISO-10303-21") == 0;
}

// IGES: fixed 80-column records; column 73 holds the section letter (S start, G global) and
// columns 74-80 the sequence number.
bool looks_like_iges(const std::string& head) {
  std::istringstream lines(head);
  std::string line;
  while (std::getline(lines, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(' ') == std::string::npos) continue;
    if (line.size() < 73) return false;
    const char section = line[72];
    if (section != 'S' && section != 'G') return false;
    const std::string number = line.substr(73);
    return number.find_first_not_of(" 0123456789") == std::string::npos &&
           number.find_first_of("0123456789") != std::string::npos;
  }
  return false;
}

}  // namespace

CadFormat detect_cad_format(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path.string() + ": no such file; check the path");
  if (fs::is_directory(path, ec)) throw Error(path.string() + ": is a folder, not a STEP or IGES file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open the file; check its permissions");
  std::string head(8192, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  if (head.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw Error(path.string() + ": the file is empty; export the part again as STEP or IGES");
  }
  if (looks_like_step(head)) return CadFormat::step;
  if (looks_like_iges(head)) return CadFormat::iges;
  return CadFormat::unknown;
}

std::string find_step_dangling_reference(const fs::path& path) {
  const std::string s = read_all(path);
  size_t i = s.find("DATA;");
  if (i == std::string::npos) return {};
  i += 5;

  // One pass over the DATA section: the instances defined, and the ones each refers to.
  std::unordered_set<long> defined;
  std::vector<std::pair<long, long>> references;  // (referring instance, referred instance)
  const auto read_number = [&s](size_t& at) {
    long n = 0;
    for (; at < s.size() && std::isdigit(static_cast<unsigned char>(s[at])); ++at) n = n * 10 + (s[at] - '0');
    return n;
  };
  while (true) {
    i = skip_blank(s, i);
    if (i >= s.size() || s.compare(i, 6, "ENDSEC") == 0) break;
    long id = -1;
    if (s[i] == '#') {
      ++i;
      id = read_number(i);
      defined.insert(id);
    }
    // Scan to the statement's ';', skipping strings ('' escapes a quote inside one).
    while (i < s.size() && s[i] != ';') {
      if (s[i] == '\'') {
        for (++i; i < s.size(); ++i) {
          if (s[i] != '\'') continue;
          if (i + 1 < s.size() && s[i + 1] == '\'') { ++i; continue; }
          break;
        }
        ++i;
      } else if (s[i] == '#') {
        ++i;
        references.emplace_back(id, read_number(i));
      } else {
        ++i;
      }
    }
    ++i;
  }
  for (const auto& [from, to] : references) {
    if (from >= 0 && !defined.count(to)) {
      // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "#" + std::string&&.
      std::string message = "#";
      message += std::to_string(from);
      message += " refers to #";
      message += std::to_string(to);
      message += ", which the file does not define";
      return message;
    }
  }
  return {};
}

}  // namespace blankflat
