#pragma once
// The `nest` subcommand's options and its run, apart from main.cpp's part options.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "nest_inputs.hpp"
#include "nest_run.hpp"

namespace blankflat::app {

/// What the command line gives `nest`; `sheets` and `rotations` as typed, parsed by
/// run_nest_command.
struct NestCommand {
  std::vector<std::filesystem::path> inputs;
  std::filesystem::path outdir;
  std::vector<std::string> sheets;
  std::string rotations = "0,90,180,270";
  NestInputOptions input;
  NestRunOptions run;
};

/// Adds `nest` and its options to `cli`, filling `command` as it parses.
CLI::App* add_nest_command(CLI::App& cli, NestCommand& command);

/// The turns `text` allows: "free" (every 15 degrees), a step in degrees ("30": 0, 30, ...,
/// 330; "0": none), or a comma-separated list of angles in [0, 360). Throws Error (bad_option)
/// for anything else.
std::vector<double> parse_rotations(const std::string& text);

/// A sheet size "LENGTHxWIDTH" in mm (x or X or *). Throws Error (bad_option) unless both are
/// numbers above 0.
StockSheet parse_sheet_size(const std::string& text);

/// Reads, nests and writes as `command` says, telling progress on a terminal and one line per
/// group unless `quiet`, and the blanks no sheet takes on stderr. Returns the exit code: 0, or
/// 1 when some copies were not nested. Throws Error as read_nest_inputs and run_nest do.
int run_nest_command(NestCommand command, bool quiet);

}  // namespace blankflat::app
