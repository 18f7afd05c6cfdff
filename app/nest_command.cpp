#include "nest_command.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/error.hpp"

namespace blankflat::app {

namespace {

constexpr double kFreeStepDeg = 15.0;

// The whole of `text` as a finite number, or NaN.
double number_of(const std::string& text) {
  size_t used = 0;
  double value = NAN;
  try {
    value = std::stod(text, &used);
  } catch (const std::logic_error&) {
    return NAN;
  }
  return used == text.size() && std::isfinite(value) ? value : NAN;
}

std::vector<double> steps_of(double step) {
  std::vector<double> turns;
  for (int k = 0; k * step < 360.0 - 1e-9; ++k) turns.push_back(k * step);
  return turns;
}

}  // namespace

std::vector<double> parse_rotations(const std::string& text) {
  const std::string bad =
      "--rotations takes free, a step in degrees (such as 90) or a list such as 0,90,180,270";
  if (text == "free") return steps_of(kFreeStepDeg);
  if (text.find(',') == std::string::npos) {
    const double step = number_of(text);
    if (std::isnan(step) || step < 0 || step > 360)
      throw Error("'" + text + "': " + bad, ErrorCode::bad_option);
    return step == 0 || step == 360 ? std::vector<double>{0.0} : steps_of(step);
  }
  std::vector<double> turns;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    const double turn = number_of(item);
    if (std::isnan(turn) || turn < 0 || turn >= 360)
      throw Error("'" + text + "': " + bad + ", each in [0, 360)", ErrorCode::bad_option);
    if (std::find(turns.begin(), turns.end(), turn) == turns.end()) turns.push_back(turn);
  }
  return turns;
}

StockSheet parse_sheet_size(const std::string& text) {
  const size_t x = text.find_first_of("xX*");
  const double length = x == std::string::npos ? NAN : number_of(text.substr(0, x));
  const double width = x == std::string::npos ? NAN : number_of(text.substr(x + 1));
  if (!(length > 0) || !(width > 0))
    throw Error("--sheet '" + text + "': give LENGTHxWIDTH in mm, both above 0, such as 3000x1500",
                ErrorCode::bad_option);
  return {length, width};
}

CLI::App* add_nest_command(CLI::App& cli, NestCommand& c) {
  CLI::App* nest = cli.add_subcommand(
      "nest", "nest blanks onto stock sheets: OUT/<thickness>/sheet-<n>.dxf, nest.html, nest.json");
  nest->add_option("INPUT", c.inputs, "flatten or batch output folders, or DXF files")->required();
  nest->add_option("-o,--output", c.outdir, "output folder")->required();
  nest->add_option("--sheet", c.sheets,
                   "stock sheet LENGTHxWIDTH in mm, repeatable (default 3000x1500)");
  nest->add_option("--strip", c.run.strip_width, "nest onto a coil strip this wide (mm) instead");
  nest->add_option("--spacing", c.run.spacing, "mm between parts")->capture_default_str();
  nest->add_option("--margin", c.run.margin, "mm kept clear along the sheet's edges")
      ->capture_default_str();
  nest->add_option("--rotations", c.rotations,
                   "turns allowed: a list of degrees, a step (such as 90), or free (every 15)")
      ->capture_default_str();
  nest->add_flag("--grain", c.run.grain,
                 "keep each blank's rolling direction along the sheet's length");
  nest->add_flag("--bend-across-grain", c.run.bend_across_grain,
                 "turn blanks so that their bend lines lie across the sheet's length");
  nest->add_option("--bend-tolerance", c.run.bend_tolerance_deg,
                   "degrees a bend line may lie off across the grain")
      ->capture_default_str();
  nest->add_flag("--in-holes,!--no-in-holes", c.run.in_holes,
                 "small blanks may go into large blanks' holes (default: on)");
  nest->add_flag("--bend-lines", c.run.bend_lines,
                 "keep each blank's bend lines, labels and marks on the sheets");
  nest->add_option("--quantity", c.input.quantity,
                   "copies of each DXF file; of each part of a folder, times its count")
      ->capture_default_str();
  nest->add_option("--thickness", c.input.thickness,
                   "sheet thickness of DXF files without a report, mm (groups the sheets)");
  nest->add_option("--time-limit", c.run.time_limit_seconds, "seconds for the whole nest")
      ->capture_default_str();
  return nest;
}

int run_nest_command(NestCommand c, bool quiet) {
  c.run.rotations = parse_rotations(c.rotations);
  if (!c.sheets.empty() && c.run.strip_width > 0)
    throw Error("give --sheet or --strip, not both", ErrorCode::bad_option);
  if (!c.sheets.empty()) {
    c.run.sheets.clear();
    for (const std::string& s : c.sheets) c.run.sheets.push_back(parse_sheet_size(s));
  }
  // Every option is checked before a file is read, and every input read before one is written.
  check_nest_run_options(c.run);
  std::error_code ec;
  if (std::filesystem::exists(c.outdir, ec) && !std::filesystem::is_directory(c.outdir, ec))
    throw Error("'" + c.outdir.string() + "' is a file, not a folder: give a folder for the nest",
                ErrorCode::bad_option);
  const NestInputs inputs = read_nest_inputs(c.inputs, c.input);
  const bool terminal = !quiet && isatty(STDERR_FILENO) != 0;
  if (terminal)
    c.run.progress = [](const std::string& line) {
      fmt::print(stderr, "\r\033[K{}", line);
      std::fflush(stderr);
    };
  const NestRunResult result = run_nest(inputs, c.outdir, c.run);
  if (terminal) fmt::print(stderr, "\r\033[K");
  for (const std::string& line : result.unplaced) fmt::print(stderr, "blankflat: {}\n", line);
  if (!quiet) {
    for (const auto& w : result.report["warnings"])
      fmt::print(stderr, "warning: {}\n", w.get<std::string>());
    for (const std::string& line : result.lines) fmt::print("{}\n", line);
    fmt::print("-> {}\n", (c.outdir / "nest.html").string());
  }
  return result.unplaced.empty() ? 0 : 1;
}

}  // namespace blankflat::app
