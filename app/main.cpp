// blankflat: the command line. It parses options, calls the stages and reports; the work is
// in the libraries (cad, mesh, flatten, export) and in pipeline.cpp / batch.cpp.

#include <fmt/core.h>
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <new>
#include <nlohmann/json.hpp>

#include "assembly.hpp"
#include "batch.hpp"
#include "cad/isolated_read.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/memory_policy.hpp"
#include "forming/material.hpp"
#include "info_text.hpp"
#include "mesh/file_kinds.hpp"
#include "nest_command.hpp"
#include "numerics/openmp_regions.hpp"
#include "part_options.hpp"
#include "pipeline.hpp"

namespace {

namespace fs = std::filesystem;
using namespace blankflat;
using nlohmann::json;

constexpr const char* kVersion = BLANKFLAT_VERSION;

// Exit codes (documented in --help and the README).
constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;
constexpr int kExitUsage = 2;
constexpr int kExitInterrupted = 130;  // 128 + SIGINT, as shells report a Ctrl-C

// Ctrl-C or SIGTERM during flatten or info: stop at once, leaving no partial file (outputs are
// written under temporary names; the one being written is removed). A reader process dies
// with this one.
extern "C" void stop_at_once(int) {
  if (const char* temporary = temporary_in_progress()) unlink(temporary);
  constexpr char kMessage[] = "blankflat: interrupted\n";
  [[maybe_unused]] const ssize_t n = write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
  _exit(kExitInterrupted);
}

void stop_at_once_on_interrupt() {
  struct sigaction action {};
  action.sa_handler = stop_at_once;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// An output folder: made when missing, never a file that is there.
const CLI::Validator kOutputFolder(
    [](std::string& text) -> std::string {
      std::error_code ec;
      if (!fs::exists(text, ec) || fs::is_directory(text, ec)) return "";
      return "'" + text + "' is a file, not a folder: give a folder for the outputs (it is made " +
             "when missing)";
    },
    "FOLDER", "output folder");

// --shard K/N, with 1 <= K <= N.
void parse_shard(const std::string& text, int& k, int& n) {
  char slash = 0;
  std::stringstream in(text);
  if (!(in >> k >> slash >> n) || slash != '/' || !in.eof()) {
    throw Error("--shard '" + text + "' is not K/N: write e.g. --shard 2/4", ErrorCode::bad_option);
  }
  if (n < 1 || k < 1 || k > n) {
    throw Error("--shard " + text + " is out of range: use K/N with 1 <= K <= N",
                ErrorCode::bad_option);
  }
}

// The options given to `command`, as typed, for people reading a batch's index: "-j 2
// --k-factor 0.33". The inputs and the output folder are left out.
std::string given_options(CLI::App* command) {
  std::string text;
  for (const CLI::Option* option : command->get_options()) {
    if (option->count() == 0 || option->get_positional() || option->get_name() == "--output")
      continue;
    const std::string name = option->get_name(false, true);
    text += (text.empty() ? "" : " ") + name.substr(0, name.find(','));
    if (option->get_expected_max() != 0) {  // a flag tells by its name alone
      for (const std::string& result : option->results()) text += " " + result;
    }
  }
  return text;
}

std::string one_line(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

void print_part_line(const fs::path& input, const fs::path& outdir, const json& report) {
  const json& blank = report["blank"];
  const json& distortion = report["distortion"];
  const auto counted = [](int n, const char* one, const char* many) {
    return fmt::format("{} {}", n, n == 1 ? one : many);
  };
  fmt::print(
      "{}: {}, {}, area {:.2f} mm2, strain rms {:.4f} % max {:.4f} %, {} -> {}\n",
      input.filename().string(), counted(blank.value("outer_contours", 0), "blank", "blanks"),
      counted(blank.value("inner_contours", 0), "hole", "holes"), blank.value("area_mm2", 0.0),
      distortion.value("strain_rms_percent", 0.0), distortion.value("strain_max_percent", 0.0),
      counted(report["flatten"].value("iterations", 0), "iteration", "iterations"),
      (outdir / (input.stem().string() + ".dxf")).string());
  for (const auto& warning : report.value("warnings", json::array())) {
    fmt::print(stderr, "warning: {}: {}\n", input.filename().string(), warning.get<std::string>());
  }
}

// One line per part of an assembly, and one for the bodies left out; true when every part has
// its blank.
bool print_assembly_lines(const fs::path& input, const fs::path& outdir, const json& report,
                          bool quiet) {
  const json& assembly = report["assembly"];
  const fs::path folder = outdir / input.stem();
  bool all = true;
  for (const json& part : assembly["parts"]) {
    const std::string name = part["name"].get<std::string>();
    const int quantity = part["quantity"].get<int>();
    if (part["status"] == "ok") {
      if (!quiet)
        fmt::print("{}: {} x{} -> {}\n", input.filename().string(), name, quantity,
                   (folder / (name + ".dxf")).string());
      continue;
    }
    all = false;
    fmt::print(stderr, "blankflat: {}: {} x{} has no blank: {}\n", input.filename().string(), name,
               quantity, one_line(part["error"].get<std::string>()));
  }
  if (!quiet) {
    int skipped = 0;
    for (const json& body : assembly["skipped"]) skipped += static_cast<int>(body["bodies"].size());
    fmt::print("{}: {} parts, {} bodies not sheet metal left out; cut list {}\n",
               input.filename().string(), assembly["parts"].size(), skipped,
               (folder / app::kCutListCsv).string());
  }
  for (const auto& warning : report.value("warnings", json::array())) {
    fmt::print(stderr, "warning: {}: {}\n", input.filename().string(), warning.get<std::string>());
  }
  return all;
}

// Every command's options as the command line fills them, and its subcommands.
struct Commands {
  bool quiet = false;
  bool verbose = false;
  app::PartOptions part;
  app::RawPartOptions raw;
  CLI::App* flatten = nullptr;
  CLI::App* info = nullptr;
  CLI::App* batch = nullptr;
  CLI::App* summary = nullptr;
  CLI::App* nest = nullptr;
  std::string input;  // flatten, info
  fs::path outdir = "out";
  bool info_json = false;
  std::vector<std::string> inputs;  // batch
  app::BatchOptions batch_options;
  std::string shard;
  bool no_html = false;           // batch, summary
  std::vector<fs::path> folders;  // summary
  fs::path summary_out;
  app::NestCommand nest_options;
};

void declare_flatten(CLI::App& cli, Commands& c) {
  c.flatten = cli.add_subcommand("flatten",
                                 "flatten one part into OUTDIR/<stem>.dxf, .svg, .json (an "
                                 "assembly: a blank per product in OUTDIR/<stem>/)");
  c.flatten->add_option("INPUT", c.input, "STEP, IGES or mesh file")->required();
  c.flatten->add_option("-o,--output", c.outdir, "output folder")
      ->capture_default_str()
      ->check(kOutputFolder);
  c.flatten->add_flag("--html", c.part.html_page,
                      "also write <stem>.html, a page with the drawing, strains, bends, "
                      "cut list, warnings and links to the files");
  add_part_options(c.flatten, c.part, c.raw);
}

void declare_info(CLI::App& cli, Commands& c) {
  c.info = cli.add_subcommand("info", "describe what a STEP or IGES file holds");
  c.info->add_option("INPUT", c.input, "STEP or IGES file")->required();
  c.info->add_flag("--json", c.info_json, "print JSON instead of text");
  c.info
      ->add_option("--read-timeout", c.part.reading.timeout_seconds,
                   "seconds the file may take to read (0: none)")
      ->capture_default_str()
      ->check(app::kNonNegative);
}

void declare_batch(CLI::App& cli, Commands& c) {
  c.batch = cli.add_subcommand("batch", "flatten many parts, each in its own worker process");
  app::BatchOptions& batch = c.batch_options;
  c.batch->add_option("INPUT", c.inputs, "files, folders (searched for STEP/IGES) or @list.txt")
      ->required();
  c.batch->add_option("-o,--output", batch.outdir, "output folder")
      ->required()
      ->check(kOutputFolder);
  c.batch->add_option("-j,--jobs", batch.jobs, "worker processes (default: number of cores)")
      ->check(app::kNonNegative);
  c.batch->add_option("--shard", c.shard,
                      "only the K-th of N slices of the sorted parts, K/N with 1 <= K <= N");
  c.batch
      ->add_option("--timeout", batch.timeout_seconds,
                   "seconds per part before it is stopped (0: none)")
      ->check(app::kNonNegative);
  c.batch
      ->add_option("--max-memory", batch.max_memory_mb,
                   "MB of address space per worker (0: memory / jobs)")
      ->check(app::kNonNegative);
  c.batch->add_flag("--force", batch.force,
                    "redo parts whose outputs are up to date, and refused parts");
  c.batch->add_flag("--retry-failed", batch.retry_failed,
                    "redo parts an earlier run refused (crashes, timeouts "
                    "and out-of-memory failures are always redone)");
  c.batch->add_flag("--no-html", c.no_html, "write no index.html and no part pages (<stem>.html)");
  add_part_options(c.batch, c.part, c.raw);
}

void declare_summary(CLI::App& cli, Commands& c) {
  c.summary = cli.add_subcommand("summary", "merge the summaries of batch shards");
  c.summary->add_option("FOLDER", c.folders, "batch output folders holding summary*.json")
      ->required();
  c.summary
      ->add_option("-o,--output", c.summary_out,
                   "where summary.json/.csv/.txt and index.html go (default: first FOLDER)")
      ->check(kOutputFolder);
  c.summary->add_flag("--no-html", c.no_html, "write no index.html");
}

void declare_program(CLI::App& cli, Commands& c) {
  cli.footer(
      "Examples:\n"
      "  blankflat flatten part.step -o out/                 out/part.dxf, part.svg, part.json\n"
      "  blankflat flatten bracket.step -o out/ --k-factor 0.44 --notes\n"
      "  blankflat flatten frame.step -o out/                an assembly: out/frame/<product>.*,\n"
      "                                                      out/frame/cutlist.csv\n"
      "  blankflat info part.step                            products, bodies, faces, thickness\n"
      "  blankflat batch parts/ @list.txt -o out/ -j 4       every part, with a summary\n"
      "  blankflat summary out/                              merge the shards' summaries\n"
      "  blankflat nest out/ -o sheets/ --sheet 3000x1500    the blanks nested onto sheets\n"
      "Each command's options: blankflat COMMAND --help");
  cli.set_version_flag("--version", kVersion);
  cli.require_subcommand(1);
  cli.fallthrough();  // -q and -v work after the subcommand too
  cli.add_flag("-q,--quiet", c.quiet, "print errors only");
  cli.add_flag(
      "-v,--verbose", c.verbose,
      "tell each stage, and let OpenCASCADE print its messages (it has some for damaged files)");
  declare_flatten(cli, c);
  declare_info(cli, c);
  declare_batch(cli, c);
  declare_summary(cli, c);
  c.nest = app::add_nest_command(cli, c.nest_options);
}

int run_info(const Commands& c) {
  if (is_mesh_file(c.input)) {
    fmt::print(stderr,
               "blankflat: info describes STEP and IGES files, and '{}' is a mesh: flatten it "
               "directly\n",
               c.input);
    return kExitUsage;
  }
  const CadInfo info = describe_isolated(c.input, c.verbose, c.part.reading);
  if (c.info_json) {
    json out = info;
    std::cout << out.dump(2) << '\n';
  } else {
    std::cout << app::info_text(info);
  }
  return kExitOk;
}

int run_nest(const Commands& c) {
  try {
    return app::run_nest_command(c.nest_options, c.quiet);
  } catch (const Error& e) {
    if (e.code() != ErrorCode::bad_option) throw;
    fmt::print(stderr, "blankflat: {}\n", one_line(e.what()));
    return kExitUsage;  // an option's value is wrong
  }
}

int run_summary(const Commands& c) {
  const fs::path where = c.summary_out.empty() ? c.folders.front() : c.summary_out;
  std::vector<fs::path> merged;
  std::string counts;
  const int code = app::merge_summaries(c.folders, where, &merged, &counts, !c.no_html);
  if (!c.quiet) {
    std::string names;
    for (const fs::path& file : merged) names += (names.empty() ? "" : ", ") + file.string();
    fmt::print("merged {}: {} -> {}\n", names, counts, (where / "summary.json").string());
  }
  return code;
}

int run_flatten(const Commands& c) {
  auto status = [&](const std::string& what) {
    if (c.verbose) fmt::print(stderr, "{}: {}\n", c.input, what);
  };
  const json report = app::flatten_part(c.input, c.outdir, c.part, status);
  if (report.contains("assembly"))
    return print_assembly_lines(c.input, c.outdir, report, c.quiet) ? kExitOk : kExitFailed;
  if (!c.quiet) print_part_line(c.input, c.outdir, report);
  return kExitOk;
}

int run_batch_command(Commands& c, int shard_k, int shard_n) {
  app::BatchOptions& batch = c.batch_options;
  std::vector<app::BatchPart> parts = app::collect_parts(c.inputs);
  if (!c.shard.empty()) {
    parts = app::shard_parts(parts, shard_k, shard_n);
    batch.summary_name = fmt::format("summary.shard-{}-of-{}", shard_k, shard_n);
  }
  batch.quiet = c.quiet;
  batch.verbose = c.verbose;
  batch.options_fingerprint = c.part.options_fingerprint;
  batch.options_text = given_options(c.batch);
  batch.html = !c.no_html;
  c.part.html_page = !c.no_html;
  const app::PartOptions& options = c.part;
  return app::run_batch(parts, batch,
                        [&options](const fs::path& part_input, const fs::path& part_outdir) {
                          return app::flatten_part(part_input, part_outdir, options);
                        });
}

// The parsed command run; Error and the other failures are the caller's to print.
int run_command(Commands& c) {
  // batch handles these itself: it stops its workers and writes the summary of what finished.
  if (!*c.batch) stop_at_once_on_interrupt();
  if (*c.info) return run_info(c);
  if (*c.nest) return run_nest(c);
  if (*c.summary) return run_summary(c);
  int shard_k = 0, shard_n = 0;
  try {
    finish_part_options(c.part, c.raw);
    if (!c.shard.empty()) parse_shard(c.shard, shard_k, shard_n);
  } catch (const Error& e) {
    fmt::print(stderr, "blankflat: {}\n", one_line(e.what()));
    return kExitUsage;  // an option's value is wrong: nothing was read yet
  }
  c.part.cad.verbose = c.verbose;
  c.part.options_fingerprint = app::options_fingerprint(c.part, kVersion);
  return *c.flatten ? run_flatten(c) : run_batch_command(c, shard_k, shard_n);
}

}  // namespace

int main(int argc, char** argv) {
  blankflat::keep_freed_memory();
  blankflat::numerics::run_openmp_regions_serially();
  CLI::App cli{
      "blankflat: flat blanks (DXF, SVG) from 3D sheet parts (STEP, IGES, OBJ, OFF, STL, PLY).\n"
      "Exit codes: 0 all ok, 1 the part (or some batch part) failed, 2 bad command line, 130 "
      "interrupted (Ctrl-C).",
      "blankflat"};
  Commands commands;
  declare_program(cli, commands);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return cli.exit(e);  // --help, --version
    fmt::print(stderr, "blankflat: {} (see --help)\n", one_line(e.what()));
    return kExitUsage;
  }
  // A batch restarts once for all its workers, which inherit the setting.
  if (*commands.batch || (*commands.flatten && blankflat::is_large_file(commands.input)))
    blankflat::use_transparent_huge_pages(argv);
  try {
    return run_command(commands);
  } catch (const Error& e) {
    fmt::print(stderr, "blankflat: {}\n", one_line(e.what()));
    return e.code() == ErrorCode::interrupted ? kExitInterrupted : kExitFailed;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr,
               "blankflat: out of memory: coarsen the mesh with --deflection or --max-edge\n");
    return kExitFailed;
  } catch (const std::exception& e) {
    fmt::print(stderr, "blankflat: unexpected failure ({}): please report it with the input file\n",
               one_line(e.what()));
    return kExitFailed;
  }
}
