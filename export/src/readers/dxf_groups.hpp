#pragma once
// Internal to export/'s DXF reader: an ASCII DXF as its groups (a code and a value, a line
// each), gathered into items, with their values parsed; every failure names the file and line.

#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace blankflat::export_detail {

/// `s` without the spaces and tabs around it.
std::string_view trimmed(std::string_view s);

struct DxfGroup {
  int code = 0;
  std::string value;
  long line = 0;  // of the value
};

/// An entity or table record: its group 0 and the groups up to the next group 0.
struct DxfItem {
  std::string type;
  long line = 0;
  std::vector<DxfGroup> groups;
};

class DxfGroups {
 public:
  /// Reads the first line: throws Error (unreadable) when the file is empty or a binary DXF.
  DxfGroups(std::istream& in, const std::string& name);

  /// The next item; false at the end of the file.
  bool next_item(DxfItem& item);

  /// The last line read.
  long line() const { return line_; }

  /// Throws Error (unreadable) naming the file, the line and `what` is wrong there.
  [[noreturn]] void fail(long line, const std::string& what) const;

  /// A value for a message: at most 40 characters, nothing unprintable.
  static std::string shown(std::string_view value);

  /// The group's value as a finite number, or a whole number; else fail().
  double number(const DxfGroup& g) const;
  int integer(const DxfGroup& g) const;

  /// The value of the item's first group `code`; empty when it has none.
  static std::string_view value_of(const DxfItem& item, int code);

 private:
  bool next_line(std::string& line);
  bool next_group(DxfGroup& group);
  template <class T>
  T parsed(const DxfGroup& g, const char* what) const;

  std::istream& in_;
  const std::string& name_;
  std::optional<std::string> pending_line_;  // the first line, read to recognise the file
  std::optional<DxfGroup> pending_group_;    // the group 0 that ends an item, read ahead
  long line_ = 0;
};

}  // namespace blankflat::export_detail
