#include "cad/k_factor.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "core/number_text.hpp"

namespace blankflat {

namespace {

bool k_in_range(double k) { return k > 0.0 && k <= 1.0; }

}  // namespace

void check_k_factor_rule(const KFactorRule& rule) {
  if (rule.source == KFactorRule::Source::value && !k_in_range(rule.value)) {
    throw Error("the K-factor must lie in (0, 1] (got " + number_text(rule.value, 4) + ")",
                ErrorCode::bad_option);
  }
  if (rule.source != KFactorRule::Source::table) return;
  if (rule.table.empty())
    throw Error("the K-factor table has no rows: give rows r_over_t,k", ErrorCode::bad_option);
  for (size_t i = 0; i < rule.table.size(); ++i) {
    const auto [r, k] = rule.table[i];
    if (!(r >= 0.0) || !std::isfinite(r) || !k_in_range(k)) {
      throw Error("K-factor table row " + std::to_string(i + 1) + " (" + number_text(r, 4) + ", " +
                      number_text(k, 4) +
                      ") is out of range: r_over_t must be >= 0 and k in (0, 1]",
                  ErrorCode::bad_option);
    }
    if (i > 0 && !(r > rule.table[i - 1][0])) {
      throw Error("K-factor table row " + std::to_string(i + 1) + ": r_over_t " +
                      number_text(r, 4) +
                      " does not rise above the row before; sort the rows by r_over_t",
                  ErrorCode::bad_option);
    }
  }
}

double k_factor_for(const KFactorRule& rule, double inner_radius, double thickness) {
  const double ratio = std::max(inner_radius, 0.0) / thickness;
  switch (rule.source) {
    case KFactorRule::Source::none:
      return 0.5;
    case KFactorRule::Source::value:
      return rule.value;
    case KFactorRule::Source::din6935: {
      const double k = ratio < 5.0 ? 0.65 + 0.5 * std::log10(ratio) : 1.0;
      if (!(k > 0.0)) {
        throw Error("DIN 6935 gives no K-factor for a bend of inner radius " +
                        number_text(inner_radius, 4) + " mm in " + number_text(thickness, 4) +
                        " mm sheet (R/t " + number_text(ratio, 4) +
                        ": its k is not positive below R/t 0.05); give --k-factor K or a table",
                    ErrorCode::bad_option);
      }
      return 0.5 * k;  // DIN's k is in units of t / 2
    }
    case KFactorRule::Source::table: {
      const auto& rows = rule.table;
      if (ratio <= rows.front()[0]) return rows.front()[1];
      if (ratio >= rows.back()[0]) return rows.back()[1];
      const auto after =
          std::upper_bound(rows.begin(), rows.end(), ratio,
                           [](double x, const std::array<double, 2>& row) { return x < row[0]; });
      const auto& [r1, k1] = *after;
      const auto& [r0, k0] = *(after - 1);
      return k0 + (k1 - k0) * (ratio - r0) / (r1 - r0);
    }
  }
  return 0.5;
}

std::vector<std::array<double, 2>> read_k_factor_table(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in)
    throw Error("cannot read the K-factor table '" + path.string() + "': check the path",
                ErrorCode::unreadable);
  std::vector<std::array<double, 2>> rows;
  std::string line;
  int number_of_line = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number_of_line;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    double r = 0.0, k = 0.0;
    std::string rest;
    if (!(fields >> r >> k) || (fields >> rest)) {
      if (rows.empty() && !header && std::isalpha(static_cast<unsigned char>(line[first]))) {
        header = true;  // a line of column names before the first row
        continue;
      }
      throw Error("K-factor table '" + path.string() + "' line " + std::to_string(number_of_line) +
                      " is not a row r_over_t,k (two numbers)",
                  ErrorCode::bad_option);
    }
    rows.push_back({r, k});
  }
  KFactorRule rule;
  rule.source = KFactorRule::Source::table;
  rule.table = rows;
  try {
    check_k_factor_rule(rule);
  } catch (const Error& e) {
    // "K-factor table row 2 ..." becomes "K-factor table 'x': row 2 ...": rows count the rows,
    // lines the file's lines.
    std::string what = e.what();
    const std::string said = "K-factor table ";
    if (what.rfind(said, 0) == 0) what.erase(0, said.size());
    throw Error("K-factor table '" + path.string() + "': " + what, ErrorCode::bad_option);
  }
  return rows;
}

}  // namespace blankflat
