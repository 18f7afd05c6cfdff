#pragma once
// One field of a CSV row (RFC 4180).

#include <string>

namespace blankflat {

/// `text` as one CSV field: as it is, or quoted with its quotes doubled when it holds a comma,
/// a quote or a line break.
inline std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

}  // namespace blankflat
