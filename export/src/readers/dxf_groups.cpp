#include "dxf_groups.hpp"

#include <fmt/format.h>

#include <charconv>
#include <istream>
#include <type_traits>

#include "core/error.hpp"
#include "core/trimesh.hpp"

namespace blankflat::export_detail {

std::string_view trimmed(std::string_view s) {
  const size_t first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

DxfGroups::DxfGroups(std::istream& in, const std::string& name) : in_(in), name_(name) {
  std::string first;
  if (!std::getline(in_, first)) {
    throw Error(name_ + " is empty: it holds no drawing; export the DXF again",
                ErrorCode::unreadable);
  }
  if (first.rfind("AutoCAD Binary DXF", 0) == 0) {
    throw Error(name_ +
                    " is a binary DXF, which blankflat does not read: save it from the CAD "
                    "program as an ASCII DXF",
                ErrorCode::unreadable);
  }
  if (first.rfind("\xEF\xBB\xBF", 0) == 0) first = first.substr(3);  // a UTF-8 byte order mark
  pending_line_ = std::move(first);
}

void DxfGroups::fail(long line, const std::string& what) const {
  throw Error(fmt::format("{}, line {}: {}; the file is damaged or no ASCII DXF: export it again "
                          "as an ASCII DXF",
                          name_, line, what),
              ErrorCode::unreadable);
}

std::string DxfGroups::shown(std::string_view value) {
  std::string out(value.substr(0, 40));
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7F) c = '?';
  }
  return value.size() > 40 ? out + "..." : out;
}

// The next line without its line end; false at the end of the file.
bool DxfGroups::next_line(std::string& line) {
  if (pending_line_) {
    line = std::move(*pending_line_);
    pending_line_.reset();
  } else if (!std::getline(in_, line)) {
    return false;
  }
  ++line_;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

// The next group; false at the end of the file.
bool DxfGroups::next_group(DxfGroup& group) {
  std::string code;
  if (!next_line(code)) return false;
  const std::string_view digits = trimmed(code);
  const auto [end, error] =
      std::from_chars(digits.data(), digits.data() + digits.size(), group.code);
  if (error != std::errc() || end != digits.data() + digits.size() || digits.empty())
    fail(line_, fmt::format("'{}' is no group code", shown(code)));
  if (!next_line(group.value)) {
    fail(line_, fmt::format("the file ends after group code {}: it is cut short", group.code));
  }
  group.line = line_;
  return true;
}

bool DxfGroups::next_item(DxfItem& item) {
  DxfGroup group;
  if (pending_group_) {
    group = std::move(*pending_group_);
    pending_group_.reset();
  } else if (!next_group(group)) {
    return false;
  }
  if (group.code != 0) fail(group.line, fmt::format("group {} where a group 0 is due", group.code));
  item.type = std::string(trimmed(group.value));
  item.line = group.line;
  item.groups.clear();
  while (next_group(group)) {
    if (group.code == 0) {
      pending_group_ = std::move(group);
      break;
    }
    item.groups.push_back(std::move(group));
  }
  return true;
}

// The group's value as a T (an optional '+' and spaces around allowed; a double finite), or
// the reader fails naming `what` it needed.
template <class T>
T DxfGroups::parsed(const DxfGroup& g, const char* what) const {
  std::string_view v = trimmed(g.value);
  if (!v.empty() && v.front() == '+') v.remove_prefix(1);
  T x{};
  const auto [end, error] = std::from_chars(v.data(), v.data() + v.size(), x);
  bool ok = error == std::errc() && end == v.data() + v.size() && !v.empty();
  if constexpr (std::is_floating_point_v<T>) ok = ok && is_finite(x);
  if (!ok) fail(g.line, fmt::format("group {} needs {}, not '{}'", g.code, what, shown(g.value)));
  return x;
}

double DxfGroups::number(const DxfGroup& g) const { return parsed<double>(g, "a number"); }
int DxfGroups::integer(const DxfGroup& g) const { return parsed<int>(g, "a whole number"); }

std::string_view DxfGroups::value_of(const DxfItem& item, int code) {
  for (const DxfGroup& g : item.groups) {
    if (g.code == code) return g.value;
  }
  return {};
}

}  // namespace blankflat::export_detail
