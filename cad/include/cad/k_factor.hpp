#pragma once
// Where the K-factor of each bend comes from: one value, DIN 6935, or a shop's table.

#include <array>
#include <filesystem>
#include <vector>

namespace blankflat {

/// The K-factor (ANSI convention, as in SolidWorks, Inventor and FreeCAD): a bend of inner
/// radius R in a sheet of thickness t has its neutral layer at R + K t.
struct KFactorRule {
  enum class Source {
    none,     ///< not given: K = 0.5 for every bend (the neutral layer in the middle)
    value,    ///< `value` for every bend
    din6935,  ///< DIN 6935: k = 0.65 + 0.5 log10(R / t) for R / t < 5, else 1. DIN states k in
              ///< units of t / 2 (neutral radius R + k t / 2), so K = k / 2.
    table,    ///< `table`, linear in R / t between rows, held constant beyond the first and last
  };
  Source source = Source::none;
  double value = 0.5;                        ///< Source::value, in (0, 1]
  std::vector<std::array<double, 2>> table;  ///< Source::table: (R / t, K) rows, R / t ascending
};

/// The K of a bend of inner radius `inner_radius` in a sheet of thickness `thickness` (mm).
/// Throws Error when the rule gives no K in (0, 1] there (DIN 6935 below R / t = 0.05, where
/// its k is not positive; a table row out of range).
double k_factor_for(const KFactorRule& rule, double inner_radius, double thickness);

/// Reads a K-factor table: CSV rows `r_over_t,k` (K in the ANSI convention, 0 < K <= 1), one
/// optional header line, blank lines and lines starting with # ignored, R / t ascending.
/// Throws Error naming the file and line when it cannot be read or a row is wrong.
std::vector<std::array<double, 2>> read_k_factor_table(const std::filesystem::path& path);

/// Checks a rule's own numbers (value in range, a table of ascending rows); throws Error.
void check_k_factor_rule(const KFactorRule& rule);

}  // namespace blankflat
