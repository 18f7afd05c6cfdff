#pragma once
// The part options of the command line (flatten and batch share them): their declaration to
// CLI11, their finishing into PartOptions, and the fingerprint that tells a batch which
// outputs are stale.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline.hpp"

namespace blankflat::app {

// Raw text of the options whose parsing needs more than CLI11's converters.
struct RawPartOptions {
  std::string thickness = "auto";
  std::string faces;
  std::string bodies;
  std::string cut_edges;
  std::string method = "default";
  std::string material;
  std::string holes = "auto";
  std::string dxf_version = "R2000";
  std::string orient = "min-rect";
  std::string side = "neutral";
  std::string forms = "stretch";
  std::string k_factor;
  std::string k_factor_table;
  std::vector<double> rolling_direction;
  std::string bend_lines = "center";
  std::string layers = "blankflat";
  bool exact_corners = false;
};

/// Declares every part option on `command`, in the "Part options" group of its help, writing
/// into `o` and `raw`.
void add_part_options(CLI::App* command, PartOptions& o, RawPartOptions& raw);

/// Completes `o` from the raw texts once parsed. Throws Error (bad_option) naming the option
/// when a value is wrong.
void finish_part_options(PartOptions& o, const RawPartOptions& raw);

/// The part options in effect, however they were spelt, as canonical JSON: every field that
/// can change a part's outputs (or whether it is refused), with enums as their numbers.
nlohmann::json resolved_options(const PartOptions& o);

/// Identifies the part options in effect and the program's `version`, so a batch rerun with
/// other options redoes parts and one with the same options spelt otherwise does not.
std::string options_fingerprint(const PartOptions& options, const std::string& version);

/// A number check whose message names the range as the help does, and never prints the
/// largest double: "> 0", ">= 0", "in [0, 0.499]".
CLI::Validator number(double lowest, bool lowest_allowed, double highest, const std::string& range);
extern const CLI::Validator kPositive;
extern const CLI::Validator kNonNegative;

}  // namespace blankflat::app
