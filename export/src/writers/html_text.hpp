#pragma once
// Internal to export/: the numbers and texts of the HTML pages, shared by the part page and the
// batch index.

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace blankflat::export_detail {

/// `v` with at most `decimals` decimals and no trailing zeros: "102.57", "40", "-0.5".
std::string short_number(double v, int decimals);

/// Percent-encodes a '/'-separated relative path for an href: every byte but unreserved ones
/// and '/', so names with '#', '?', '%', spaces or quotes still lead to their file.
std::string url_path(const std::string& path);

/// A number from a nested path of keys, when it is there and a number.
std::optional<double> number_at(const nlohmann::json& j, std::initializer_list<const char*> keys);

/// `v` with `decimals` decimals and `unit`, or a dash when unknown.
std::string fixed(std::optional<double> v, int decimals, const char* unit = "");

/// The string at `key`, or "" when it is not there or not a string.
std::string text_at(const nlohmann::json& j, const char* key);

}  // namespace blankflat::export_detail
