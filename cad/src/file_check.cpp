#include "file_check.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace blankflat {

namespace fs = std::filesystem;

namespace {

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw Error(path.string() + ": cannot open the file; check that it exists and is readable",
                ErrorCode::unreadable);
  // One read into a string of the file's size, where the size is known (not a pipe).
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0);
  if (size > 0 && in) {
    std::string text(static_cast<size_t>(size), '\0');
    in.read(text.data(), size);
    text.resize(static_cast<size_t>(in.gcount()));
    return text;
  }
  in.clear();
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

// The first control character in a CAD file's text, or "". STEP and IGES files are text;
// OpenCASCADE's readers take a NUL for the end of a token and lose or misread what is around it.
std::string control_character_fault(const std::string& s, const char* format) {
  const auto control = std::find_if(s.begin(), s.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return (u < 0x20 && !std::isspace(u)) || u == 0x7f;
  });
  if (control == s.end()) return {};
  const auto u = static_cast<unsigned char>(*control);
  const char* const hex = "0123456789abcdef";
  std::string message = "byte ";
  message += std::to_string(control - s.begin() + 1);
  message += " is the control character 0x";
  message += hex[u >> 4];
  message += hex[u & 15];
  message += ", which no ";
  message += format;
  message += " text holds";
  return message;
}

// IGES: the lines of the global (G), directory (D) and parameter (P) sections. A section line
// has 80 columns, its section letter in column 73 and its sequence number in 74-80.
struct IgesSections {
  std::string global;  // columns 1-72 of the G lines, joined
  std::vector<std::string> directory, parameter;
  size_t odd_line = 0, odd_width = 0;  // the first non-empty line not 80 columns wide, if any
  size_t unlettered_line = 0;          // the first 80-column line without a section letter, if any
};

IgesSections iges_sections(const std::string& text) {
  IgesSections out;
  std::istringstream lines(text);
  std::string line;
  for (size_t number = 1; std::getline(lines, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty() && line.size() != 80 && out.odd_line == 0) {
      out.odd_line = number;
      out.odd_width = line.size();
    }
    if (line.size() < 80) continue;
    if (std::string("SGDPT").find(line[72]) == std::string::npos && out.unlettered_line == 0)
      out.unlettered_line = number;
    if (line[72] == 'G') out.global += line.substr(0, 72);
    if (line[72] == 'D') out.directory.push_back(line);
    if (line[72] == 'P') out.parameter.push_back(line);
  }
  return out;
}

// The whole number in columns [first, first + width) of a line, spaces around it allowed.
std::optional<long> field_number(const std::string& line, size_t first, size_t width) {
  if (line.size() < first + width) return std::nullopt;
  std::string field = line.substr(first, width);
  const size_t begin = field.find_first_not_of(' '), last = field.find_last_not_of(' ');
  if (begin == std::string::npos) return std::nullopt;
  field = field.substr(begin, last - begin + 1);
  const size_t digits = field[0] == '-' || field[0] == '+' ? 1 : 0;
  if (field.size() == digits || field.size() > 10 ||
      field.find_first_not_of("0123456789", digits) != std::string::npos)
    return std::nullopt;
  return std::stol(field);
}

// A gap in a section's sequence numbers, which must run 1, 2, 3, ...: lines lost or run together.
std::string sequence_fault(const std::vector<std::string>& lines, const std::string& section) {
  for (size_t k = 0; k < lines.size(); ++k) {
    const std::optional<long> number = field_number(lines[k], 73, 7);
    if (number == static_cast<long>(k + 1)) continue;
    std::string message = section + " line " + std::to_string(k + 1);
    if (!number || *number < 0) return message + " has no sequence number";
    return message + " is missing (the next one is numbered " + std::to_string(*number) + ")";
  }
  return {};
}

// The parameter and record delimiters the global section declares (',' and ';' unless it says).
std::pair<char, char> iges_delimiters(const std::string& global) {
  char separator = ',', terminator = ';';
  size_t next = 0;  // where the separator after the first field stands
  if (global.size() > 2 && global.compare(0, 2, "1H") == 0) {
    separator = global[2];
    next = 3;
  }
  if (global.size() > next + 3 && global.compare(next + 1, 2, "1H") == 0)
    terminator = global[next + 3];
  return {separator, terminator};
}

// One entity's parameters: columns 1-64 of the parameter lines from `first` on, split at the
// separator, up to the terminator. A Hollerith string (nH followed by n characters) is one
// parameter, whatever it holds. Read like OpenCASCADE does, to the terminator: some writers
// give wrong line counts in the directory.
std::vector<std::string> entity_parameters(const std::vector<std::string>& lines, long first,
                                           char separator, char terminator) {
  std::string text;
  for (size_t k = first - 1; k < lines.size(); ++k) {
    text += lines[k].substr(0, 64);
    if (lines[k].find(terminator) < 64) break;
  }
  std::vector<std::string> out;
  std::string token;
  // Blanks around a parameter do not count; a blank inside one (as in "1 1") makes it neither
  // a number nor a string, as it does for OpenCASCADE.
  const auto finish = [&out, &token] {
    out.push_back(token.substr(0, token.find_last_not_of(' ') + 1));
    token.clear();
  };
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == separator || c == terminator) {
      finish();
      if (c == terminator) return out;
      continue;
    }
    if (c == 'H' && !token.empty() && token.size() < 6 &&
        std::all_of(token.begin(), token.end(), ::isdigit)) {
      const size_t length = std::stoul(token);
      token += text.substr(i, length + 1);
      i += length;
      continue;
    }
    if (c != ' ' || !token.empty()) token += c;
  }
  finish();
  return out;
}

// True for an IGES integer or real: digits with an optional sign, point and exponent (E or D).
bool is_iges_number(const std::string& t) {
  size_t i = t[0] == '+' || t[0] == '-' ? 1 : 0;
  const size_t integer = t.find_first_not_of("0123456789", i);
  size_t digits = std::min(integer, t.size()) - i;
  i = std::min(integer, t.size());
  if (i < t.size() && t[i] == '.') {
    const size_t fraction = std::min(t.find_first_not_of("0123456789", i + 1), t.size());
    digits += fraction - i - 1;
    i = fraction;
  }
  if (digits == 0) return false;
  if (i < t.size() && (t[i] == 'E' || t[i] == 'e' || t[i] == 'D' || t[i] == 'd')) {
    ++i;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    const size_t exponent = std::min(t.find_first_not_of("0123456789", i), t.size());
    if (exponent == i) return false;
    i = exponent;
  }
  return i == t.size();
}

// The first parameter that is neither empty (a default), a number nor a Hollerith string, or "".
// OpenCASCADE 7.6 reads such a coordinate of a line as a failed entity and later crashes
// building a wire from it.
std::string parameter_fault(const std::vector<std::string>& p) {
  for (size_t k = 0; k < p.size(); ++k) {
    const std::string& t = p[k];
    const size_t h = t.find('H');
    const bool hollerith =
        h > 0 && h != std::string::npos && t.find_first_not_of("0123456789") == h;
    if (t.empty() || hollerith || is_iges_number(t)) continue;
    std::string shown;
    for (const char c : t.substr(0, 24))
      shown += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
    return ": its parameter " + std::to_string(k) + " (\"" + shown +
           "\") is neither a number nor a string";
  }
  return {};
}

// The whole number parameter p[k], if there is one.
std::optional<long> parameter_number(const std::vector<std::string>& p, size_t k) {
  return k < p.size() ? field_number(p[k], 0, p[k].size()) : std::nullopt;
}

// What is wrong with the parameters p of a B-spline curve (126) or surface (128), or "": indices
// or degrees below 0, or fewer parameters than they call for, which OpenCASCADE 7.6 meets by
// initialising the B-spline from arrays it never made.
std::string bspline_fault(long type, const std::vector<std::string>& p) {
  std::vector<long long> head;  // the upper indices, then the degrees
  for (size_t k = 1; k <= (type == 126 ? 2u : 4u); ++k) {
    const std::optional<long> n = parameter_number(p, k);
    if (!n || *n < 0)
      return ": its upper indices and degrees are not all whole numbers of at least 0";
    head.push_back(*n);
  }
  // Type, indices, degrees and flags; knots; weights and poles (x, y, z); parameter range.
  const long long needed = type == 126 ? 7 + (head[0] + head[1] + 2) + 4 * (head[0] + 1) + 2
                                       : 10 + (head[0] + head[2] + 2) + (head[1] + head[3] + 2) +
                                             4 * (head[0] + 1) * (head[1] + 1) + 4;
  if (static_cast<long long>(p.size()) >= needed) return {};
  return ": the B-spline has " + std::to_string(p.size()) + " of the " + std::to_string(needed) +
         " parameters its indices and degrees call for";
}

// What is wrong with the parameters p of a B-rep loop (508), or "": an edge whose list pointer
// is missing or names no vertex or edge list (502, 504), which OpenCASCADE 7.6 dereferences
// while still reading the file.
std::string loop_fault(const IgesSections& file, const std::vector<std::string>& p) {
  const std::optional<long> edges = parameter_number(p, 1);
  if (!edges || *edges < 1) return {};  // OpenCASCADE reports an empty loop itself
  size_t k = 2;
  for (long e = 1; e <= *edges; ++e) {
    const std::optional<long> list = parameter_number(p, k + 1),
                              curves = parameter_number(p, k + 4);
    const std::string edge = ": edge " + std::to_string(e) + " of " + std::to_string(*edges);
    if (!list || !curves) return edge + " is missing or not given in numbers";
    const bool in_directory =
        *list > 0 && *list % 2 == 1 && static_cast<size_t>(*list) < file.directory.size();
    const std::optional<long> type =
        in_directory ? field_number(file.directory[*list - 1], 0, 8) : std::nullopt;
    if (type != 502L && type != 504L)
      return edge + ": its list pointer " + std::to_string(*list) + " names no vertex or edge list";
    k += 5 + 2 * static_cast<size_t>(std::max(0L, std::min(*curves, 1000000L)));
  }
  return {};
}

// What is wrong with the parameters p of a B-rep face (510), or "": no loops, for which
// OpenCASCADE 7.6 makes no loop array and then initialises the face from it.
std::string face_fault(const std::vector<std::string>& p) {
  const std::optional<long> loops = parameter_number(p, 2);
  if (loops && *loops >= 1) return {};
  return ": its number of loops is not a whole number of at least 1";
}

// What is wrong with the entity whose first directory line is directory[d] (0-based), or "".
// The entities a composite curve (102), a curve on a surface (142) or a trimmed surface (144)
// is made of, as directory line numbers: the references through which a damaged file can lead
// back to where it started, a cycle that OpenCASCADE's reference-counted entities never free.
std::vector<long> part_pointers(long type, const std::vector<std::string>& p) {
  const auto count = [&p](size_t k) {
    return static_cast<size_t>(
        std::clamp(parameter_number(p, k).value_or(0), 0L, static_cast<long>(p.size())));
  };
  std::vector<size_t> at;
  if (type == 102)
    for (size_t k = 0; k < count(1); ++k) at.push_back(2 + k);
  if (type == 142) at = {2, 3, 4};
  if (type == 144) {
    at = {1, 4};
    for (size_t k = 0; k < count(3); ++k) at.push_back(5 + k);
  }
  std::vector<long> pointers;
  for (const size_t k : at) {
    const std::optional<long> pointer = parameter_number(p, k);
    if (pointer && *pointer > 0) pointers.push_back(*pointer);
  }
  return pointers;
}

// `parts` gains the entity's (directory line, part) pairs.
std::string entity_fault(const IgesSections& file, size_t d, char separator, char terminator,
                         std::vector<std::pair<long, long>>& parts) {
  const std::optional<long> type = field_number(file.directory[d], 0, 8),
                            start = field_number(file.directory[d], 8, 8);
  const std::string line = "directory line " + std::to_string(d + 1);
  if (!type || !start) return line + ": its entity type or parameter line is not a number";
  const long lines = static_cast<long>(file.parameter.size());
  const std::string entity = "entity " + std::to_string(*type) + " at " + line;
  if (*start < 1 || *start > lines)
    return entity + ": its parameters start on line " + std::to_string(*start) + " of the file's " +
           std::to_string(lines) + " parameter lines";
  const std::vector<std::string> p =
      entity_parameters(file.parameter, *start, separator, terminator);
  std::string fault = parameter_fault(p);
  if (fault.empty() && (*type == 126 || *type == 128)) fault = bspline_fault(*type, p);
  if (fault.empty() && *type == 508) fault = loop_fault(file, p);
  if (fault.empty() && *type == 510) fault = face_fault(p);
  for (const long part : part_pointers(*type, p))
    parts.emplace_back(static_cast<long>(d + 1), part);
  return fault.empty() ? fault : entity + fault;
}

// Numbers 0..n-1 for the ids a file gives its instances (STEP) or entities (IGES), in order of
// id: a table when the ids are compact, as exporters write them, else a sorted list, since a
// damaged file may hold any number. Hash sets of the ids took 20 ms of a 1.2 MB file's check.
class IdNumbers {
 public:
  explicit IdNumbers(std::vector<long> ids) : sorted_(std::move(ids)) {
    if (sorted_.empty()) return;
    const auto [low, high] = std::minmax_element(sorted_.begin(), sorted_.end());
    const bool compact = *low >= 0 && *high / 4 <= static_cast<long>(sorted_.size()) + 1024;
    if (compact) {
      table_.assign(static_cast<size_t>(*high) + 1, -1);
      for (const long id : sorted_) table_[static_cast<size_t>(id)] = 0;
      int number = 0;
      for (int& slot : table_)
        if (slot == 0) slot = number++;
      count_ = number;
      sorted_.clear();
    } else {
      std::sort(sorted_.begin(), sorted_.end());
      sorted_.erase(std::unique(sorted_.begin(), sorted_.end()), sorted_.end());
      count_ = static_cast<int>(sorted_.size());
    }
  }
  /// The id's number, or -1 when it is not among the ids.
  int find(long id) const {
    if (!table_.empty())
      return id >= 0 && id < static_cast<long>(table_.size()) ? table_[static_cast<size_t>(id)]
                                                              : -1;
    const auto it = std::lower_bound(sorted_.begin(), sorted_.end(), id);
    return it != sorted_.end() && *it == id ? static_cast<int>(it - sorted_.begin()) : -1;
  }
  int size() const { return count_; }

 private:
  std::vector<long> sorted_;
  std::vector<int> table_;
  int count_ = 0;
};

// The instances of the first cycle of references found (a -> b -> ... -> a), or none, searched
// from the referring instances in file order. Shape data in a STEP file refers only downwards
// (face to loop to edge to vertex to point), and OpenCASCADE follows such a cycle until its
// stack overflows.
std::vector<long> reference_cycle(const std::vector<std::pair<long, long>>& references) {
  std::vector<long> ids;
  ids.reserve(2 * references.size());
  for (const auto& [from, to] : references) {
    if (from < 0) continue;
    ids.push_back(from);
    ids.push_back(to);
  }
  const IdNumbers numbers(ids);
  const int n = numbers.size();
  std::vector<long> id_of(static_cast<size_t>(n));
  for (const long id : ids) id_of[static_cast<size_t>(numbers.find(id))] = id;
  // Each instance's references, in file order, as one array with offsets.
  std::vector<int> first(static_cast<size_t>(n) + 1, 0), targets(ids.size() / 2);
  for (size_t k = 0; k < ids.size(); k += 2) ++first[static_cast<size_t>(numbers.find(ids[k])) + 1];
  for (int v = 0; v < n; ++v) first[v + 1] += first[v];
  std::vector<int> filled(first.begin(), first.end() - 1);
  for (size_t k = 0; k < ids.size(); k += 2)
    targets[filled[numbers.find(ids[k])]++] = numbers.find(ids[k + 1]);
  // Depth-first, without recursion (the chains are as long as the file is deep): 1 while an
  // instance is on the path, 2 once everything below it is done.
  std::vector<unsigned char> state(static_cast<size_t>(n), 0);
  std::vector<std::pair<int, int>> path;  // (instance, next reference to follow)
  for (size_t k = 0; k < ids.size(); k += 2) {
    const int root = numbers.find(ids[k]);
    if (state[root] != 0) continue;
    path.assign(1, {root, first[root]});
    state[root] = 1;
    while (!path.empty()) {
      auto& [v, next] = path.back();
      if (next == first[v + 1]) {
        state[v] = 2;
        path.pop_back();
        continue;
      }
      const int to = targets[next++];
      if (state[to] == 1) {
        size_t start = 0;
        while (path[start].first != to) ++start;
        std::vector<long> cycle;
        for (size_t p = start; p < path.size(); ++p) cycle.push_back(id_of[path[p].first]);
        return cycle;
      }
      if (state[to] == 0) {
        state[to] = 1;
        path.emplace_back(to, first[to]);
      }
    }
  }
  return {};
}

}  // namespace

CadFormat detect_cad_format(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw Error(path.string() + ": no such file; check the path", ErrorCode::unreadable);
  if (fs::is_directory(path, ec))
    throw Error(path.string() + ": is a folder, not a STEP or IGES file", ErrorCode::unreadable);
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw Error(path.string() + ": cannot open the file; check its permissions",
                ErrorCode::unreadable);
  std::string head(8192, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  if (head.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw Error(path.string() + ": the file is empty; export the part again as STEP or IGES",
                ErrorCode::unreadable);
  }
  if (looks_like_step(head)) return CadFormat::step;
  if (looks_like_iges(head)) return CadFormat::iges;
  return CadFormat::unknown;
}

CadFormat check_cad_file(const fs::path& path) {
  const std::string name = path.string();
  const CadFormat format = detect_cad_format(path);
  if (format == CadFormat::unknown) {
    throw Error(name +
                    ": not a STEP or IGES file (no ISO-10303-21 header, no IGES records); "
                    "export the part as STEP (AP203/AP214/AP242) or IGES, or give a mesh as .obj, "
                    ".off, .stl or .ply",
                ErrorCode::unreadable);
  }
  const bool step = format == CadFormat::step;
  const std::string broken =
      step ? find_step_broken_reference(path) : find_iges_broken_structure(path);
  if (!broken.empty()) {
    throw Error(name + ": damaged " + (step ? "STEP" : "IGES") + " file: " + broken +
                    "; export it again from the CAD system",
                ErrorCode::damaged_file);
  }
  return format;
}

std::string find_step_broken_reference(const fs::path& path) {
  const std::string s = read_all(path);
  if (std::string fault = control_character_fault(s, "STEP"); !fault.empty()) return fault;
  size_t i = s.find("DATA;");
  if (i == std::string::npos) return {};
  i += 5;

  // One pass over the DATA section: the instances defined, and the ones each refers to.
  std::vector<long> defined;
  std::vector<std::pair<long, long>> references;  // (referring instance, referred instance)
  // A damaged file may hold an instance number of any length: it saturates instead of overflowing.
  const auto read_number = [&s](size_t& at) {
    long n = 0;
    for (; at < s.size() && std::isdigit(static_cast<unsigned char>(s[at])); ++at) {
      n = n > (std::numeric_limits<long>::max() - 9) / 10 ? std::numeric_limits<long>::max()
                                                          : n * 10 + (s[at] - '0');
    }
    return n;
  };
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "#" + std::string&&.
  const auto label = [](long id) {
    std::string text = "#";
    text += std::to_string(id);
    return text;
  };
  // OpenCASCADE's reader makes records of the pieces of a statement it cannot parse (a
  // runaway string, unbalanced parentheses, text after the section) and leaks some of them.
  std::string syntax_fault;
  long last = -1;  // the last instance whose definition starts
  bool ended = false;
  while (true) {
    i = skip_blank(s, i);
    if (i >= s.size()) break;
    if (s.compare(i, 6, "ENDSEC") == 0) {
      // Edition 3 allows further DATA sections; only they or the file's end may follow.
      i = skip_blank(s, i + 6);
      if (i < s.size() && s[i] == ';') i = skip_blank(s, i + 1);
      if (s.compare(i, 4, "DATA") == 0 && s.find(';', i) != std::string::npos) {
        i = s.find(';', i) + 1;
        continue;
      }
      ended = true;
      if (s.compare(i, 16, "END-ISO-10303-21") != 0 && syntax_fault.empty()) {
        syntax_fault = "something other than END-ISO-10303-21 follows the DATA section";
      }
      break;
    }
    long id = -1;
    if (s[i] == '#') {
      ++i;
      id = read_number(i);
      defined.push_back(id);
      last = id;
    }
    // Scan to the statement's ';', skipping strings ('' escapes a quote inside one).
    int depth = 0;
    while (i < s.size() && s[i] != ';') {
      if (s[i] == '\'') {
        for (++i; i < s.size(); ++i) {
          if (s[i] != '\'') continue;
          if (i + 1 < s.size() && s[i + 1] == '\'') {
            ++i;
            continue;
          }
          break;
        }
        ++i;
      } else if (s[i] == '#') {
        ++i;
        references.emplace_back(id, read_number(i));
      } else {
        depth += s[i] == '(' ? 1 : s[i] == ')' ? -1 : 0;
        ++i;
      }
    }
    if (depth != 0 && i < s.size() && syntax_fault.empty()) {
      syntax_fault = (id >= 0 ? label(id) : std::string("a statement")) +
                     " opens and closes different numbers of parentheses";
    }
    ++i;
  }
  const IdNumbers defined_numbers(std::move(defined));
  for (const auto& [from, to] : references) {
    if (from >= 0 && defined_numbers.find(to) < 0) {
      std::string message = label(from);
      message += " refers to ";
      message += label(to);
      message += ", which the file does not define";
      return message;
    }
  }
  if (!ended) {
    std::string message = "the DATA section does not end (no ENDSEC after ";
    message += last >= 0 ? label(last) : std::string("its start");
    message += "): the file is cut short, or a quote or a ';' is missing";
    return message;
  }
  if (!syntax_fault.empty()) return syntax_fault;
  const std::vector<long> cycle = reference_cycle(references);
  if (cycle.empty()) return {};
  std::string message = label(cycle.front());
  message += " refers back to itself (";
  for (size_t k = 0; k < cycle.size() && k < 8; ++k) message += label(cycle[k]) + " -> ";
  message += cycle.size() > 8 ? "... -> " : "";
  message += label(cycle.front());
  message += ")";
  return message;
}

std::string find_iges_broken_structure(const fs::path& path) {
  const std::string text = read_all(path);
  if (std::string fault = control_character_fault(text, "IGES"); !fault.empty()) return fault;
  const IgesSections file = iges_sections(text);
  if (std::string fault = sequence_fault(file.directory, "directory"); !fault.empty()) return fault;
  // Each entity takes two directory lines.
  if (file.directory.size() % 2 == 1)
    return "the directory ends in the middle of an entity (line " +
           std::to_string(file.directory.size()) + ")";
  if (std::string fault = sequence_fault(file.parameter, "parameter"); !fault.empty()) return fault;
  const auto [separator, terminator] = iges_delimiters(file.global);
  std::vector<std::pair<long, long>> parts;
  for (size_t d = 0; d < file.directory.size(); d += 2) {
    if (std::string fault = entity_fault(file, d, separator, terminator, parts); !fault.empty())
      return fault;
  }
  if (const std::vector<long> cycle = reference_cycle(parts); !cycle.empty()) {
    std::string message =
        "directory line " + std::to_string(cycle.front()) + " is a part of itself (";
    for (size_t k = 0; k < cycle.size() && k < 8; ++k) message += std::to_string(cycle[k]) + " -> ";
    message += cycle.size() > 8 ? "... -> " : "";
    return message + std::to_string(cycle.front()) + ")";
  }
  // Last, so that a lost line is named as such. OpenCASCADE's line reader overruns on others.
  if (file.odd_line != 0)
    return "line " + std::to_string(file.odd_line) + " has " + std::to_string(file.odd_width) +
           " columns, not the 80 of every IGES line (the file is cut short, or lines were joined "
           "or split)";
  if (file.unlettered_line != 0)
    return "line " + std::to_string(file.unlettered_line) +
           " has no section letter (S, G, D, P or T) in column 73";
  return {};
}

}  // namespace blankflat
