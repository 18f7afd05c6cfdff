#include "batch.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <map>
#include <new>
#include <set>
#include <sstream>
#include <thread>

#include "assembly.hpp"
#include "core/atomic_file.hpp"
#include "core/child_process.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "export/html.hpp"
#include "mesh/file_kinds.hpp"
#include "pipeline.hpp"
#include "progress.hpp"

namespace blankflat::app {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

// The name a folder input contributes to its parts' keys; "." and "dir/" have no filename().
fs::path folder_name(const fs::path& folder) {
  fs::path name = fs::weakly_canonical(folder).filename();
  return name.empty() ? fs::path("root") : name;
}

// A part's output folder: its file name with the extension joined by '_' (part_step/), so
// the folder is not taken for a file and part.step beside part.igs keeps its own.
fs::path part_folder(const fs::path& relative) {
  std::string ext = relative.extension().string();
  if (!ext.empty()) ext[0] = '_';
  return relative.parent_path() / (relative.stem().string() + ext);
}

void add_input(const fs::path& input, const fs::path& base, std::vector<BatchPart>& parts);

void add_list(const fs::path& list, std::vector<BatchPart>& parts) {
  std::ifstream in(list);
  if (!in)
    throw Error("cannot read the list file '" + list.string() + "': check the path after '@'",
                ErrorCode::unreadable);
  std::string line;
  bool any = false;
  for (int number = 1; std::getline(in, line); ++number) {
    line.erase(0, line.find_first_not_of(" \t\r"));
    line.erase(line.find_last_not_of(" \t\r") + 1);
    if (line.empty() || line[0] == '#') continue;
    any = true;
    const fs::path entry =
        fs::path(line).is_absolute() ? fs::path(line) : list.parent_path() / line;
    std::error_code ec;
    if (!fs::exists(entry, ec)) {
      // One missing entry is one failed part, not a failed batch.
      parts.push_back({entry, part_folder(entry.filename()),
                       "'" + list.string() + "' line " + std::to_string(number)});
      continue;
    }
    add_input(entry, {}, parts);
  }
  if (!any)
    throw Error("the list file '" + list.string() + "' names no parts: put one path per line",
                ErrorCode::unreadable);
}

void add_input(const fs::path& given, const fs::path& base, std::vector<BatchPart>& parts) {
  const fs::path input = given.is_absolute() || base.empty() ? given : base / given;
  if (!fs::exists(input)) {
    throw Error("batch input '" + input.string() + "' does not exist: check the path",
                ErrorCode::unreadable);
  }
  if (fs::is_directory(input)) {
    const fs::path name = folder_name(input);
    for (const auto& entry : fs::recursive_directory_iterator(input)) {
      if (entry.is_regular_file() && is_cad_file(entry.path())) {
        parts.push_back({entry.path(), name / part_folder(fs::relative(entry.path(), input)), {}});
      }
    }
    return;
  }
  parts.push_back({input, part_folder(input.filename()), {}});
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// What the summary keeps of a part's report, so scripts can sort and filter parts.
json key_figures(const json& report) {
  json figures = json::object();
  auto copy = [&](const char* section, const char* key) {
    if (report.contains(section) && report[section].contains(key)) {
      figures[key] = report[section][key];
    }
  };
  for (const char* key :
       {"area_mm2", "perimeter_mm", "bbox_mm", "outer_contours", "inner_contours"}) {
    copy("blank", key);
  }
  // Unitless, so named apart from the blank's area in mm^2.
  if (report.contains("distortion")) {
    figures["angle_distortion"] = report["distortion"].value("angle", json());
    figures["area_distortion"] = report["distortion"].value("area", json());
  }
  for (const char* key :
       {"strain_rms_percent", "strain_max_percent", "thinning_max_percent", "flipped_triangles"}) {
    copy("distortion", key);
  }
  if (report.contains("blank") && report["blank"].contains("bbox_mm") &&
      report["blank"]["bbox_mm"].size() == 2) {
    figures["blank_w_mm"] = report["blank"]["bbox_mm"][0];
    figures["blank_h_mm"] = report["blank"]["bbox_mm"][1];
  }
  copy("settings", "k_factor");
  copy("settings", "k_factor_source");
  copy("settings", "method");
  // A one-step blank's forming figures, named apart from the flat pattern's own.
  if (report.contains("forming") && report["forming"].is_object()) {
    const json& forming = report["forming"];
    for (const char* key : {"thickness_min_mm", "thinning_max_percent", "thickening_max_percent",
                            "major_strain_max"}) {
      if (forming.contains(key)) figures[std::string("forming_") + key] = forming[key];
    }
    if (forming.contains("zones") && forming["zones"].is_object()) {
      for (const auto& [zone, share] : forming["zones"].items()) figures["forming_" + zone] = share;
    }
  }
  copy("part", "material");
  copy("flatten", "iterations");
  copy("flatten", "converged");
  if (report.contains("cut_list")) {
    const json& cut = report["cut_list"];
    figures["bend_count"] = cut.value("bends", 0);
    for (const char* key : {"holes", "cutouts", "outer_cut_mm", "inner_cut_mm", "thickness_mm",
                            "mass_kg", "warnings"}) {
      if (cut.contains(key)) figures[key] = cut[key];
    }
    if (cut.contains("min_rect_mm") && cut["min_rect_mm"].size() == 2) {
      figures["min_rect_w_mm"] = cut["min_rect_mm"][0];
      figures["min_rect_h_mm"] = cut["min_rect_mm"][1];
    }
  }
  return figures;
}

// The rows of an assembly's parts: each developed part's key figures from its own report in
// `folder`/<stem>/ (where flatten_assembly wrote it), or why it failed. Empty for a single part.
json product_figures(const json& report, const fs::path& folder, const fs::path& input) {
  json products = json::array();
  if (!report.contains("assembly")) return products;
  for (const json& part : report["assembly"].value("parts", json::array())) {
    json row = {{"name", part.value("name", "")},     {"quantity", part.value("quantity", 1)},
                {"status", part.value("status", "")}, {"error", part.value("error", "")},
                {"code", part.value("code", "")},     {"figures", json::object()}};
    if (part.value("status", "") == "ok") {
      try {
        std::ifstream in(folder / input.stem() / part.value("report", ""));
        row["figures"] = key_figures(json::parse(in));
      } catch (const json::exception&) {
        row["status"] = "failed";
        row["error"] = "its report cannot be read: run the batch again with --force";
      }
    }
    products.push_back(row);
  }
  return products;
}

struct Record {
  std::string input;
  std::string output;
  std::string status;  // ok, failed, skipped
  std::string error;
  std::string code;      // a failed part's ErrorCode, by code_name()
  bool refused = false;  // failed with an Error of the part's own: the same again on a rerun
  double seconds = 0.0;
  json figures = json::object();
  /// An assembly's parts (flatten_assembly): {name, quantity, status, error, code, figures},
  /// each a row of the summary and the index of its own.
  json products = json::array();
  /// The part as a user names it: its output folder's parent and its file name (cad/a.step).
  std::string name() const {
    return (fs::path(output).parent_path() / fs::path(input).filename()).string();
  }
};

json to_json(const Record& record) {
  return {{"input", record.input},     {"output", record.output},   {"status", record.status},
          {"error", record.error},     {"code", record.code},       {"refused", record.refused},
          {"seconds", record.seconds}, {"figures", record.figures}, {"products", record.products}};
}

Record record_from_json(const json& part) {
  Record record;
  record.input = part.value("input", "");
  record.output = part.value("output", "");
  record.status = part.value("status", "");
  record.error = part.value("error", "");
  record.code = part.value("code", "");
  record.refused = part.value("refused", false);
  record.seconds = part.value("seconds", 0.0);
  record.figures = part.value("figures", json::object());
  record.products = part.value("products", json::array());
  return record;
}

// The part failed, or one of its assembly's parts did (whose blank the others' do not replace).
bool failed_in(const Record& record) {
  return record.status == "failed" ||
         std::any_of(record.products.begin(), record.products.end(),
                     [](const json& product) { return product.value("status", "") == "failed"; });
}

// "5 parts: 2 ok, 2 skipped, 1 failed": the statuses as the files write them.
std::string counts_line(const std::vector<Record>& records) {
  int ok = 0, skipped = 0, failed = 0;
  for (const Record& record : records)
    ++(record.status == "ok" ? ok : record.status == "skipped" ? skipped : failed);
  return std::to_string(records.size()) + " parts: " + std::to_string(ok) + " ok, " +
         std::to_string(skipped) + " skipped, " + std::to_string(failed) + " failed";
}

// The error without the part's path in front, for lines that name the part already.
std::string error_of_part(const Record& record) {
  const std::string prefix = record.input + ": ";
  return record.error.rfind(prefix, 0) == 0 ? record.error.substr(prefix.size()) : record.error;
}

std::string figure_text(const json& figures, const char* key) {
  if (!figures.contains(key) || figures[key].is_null()) return "";
  const json& value = figures[key];
  if (value.is_number_float()) {
    // What a person reads; the reports keep full precision.
    std::ostringstream out;
    out.precision(4);
    out << value.get<double>();
    return out.str();
  }
  return value.is_string() ? value.get<std::string>() : value.dump();
}

// The figures, then the cut list, then a one-step blank's forming figures (zones: area
// fractions).
constexpr const char* kCsvFigures[] = {"blank_w_mm",
                                       "blank_h_mm",
                                       "area_mm2",
                                       "perimeter_mm",
                                       "thickness_mm",
                                       "k_factor",
                                       "k_factor_source",
                                       "angle_distortion",
                                       "area_distortion",
                                       "strain_rms_percent",
                                       "strain_max_percent",
                                       "thinning_max_percent",
                                       "flipped_triangles",
                                       "iterations",
                                       "converged",
                                       "bend_count",
                                       "holes",
                                       "cutouts",
                                       "outer_cut_mm",
                                       "inner_cut_mm",
                                       "min_rect_w_mm",
                                       "min_rect_h_mm",
                                       "mass_kg",
                                       "warnings",
                                       "method",
                                       "forming_thickness_min_mm",
                                       "forming_thinning_max_percent",
                                       "forming_thickening_max_percent",
                                       "forming_major_strain_max",
                                       "forming_crack",
                                       "forming_marginal",
                                       "forming_safe",
                                       "forming_insufficient_stretch",
                                       "forming_wrinkle_tendency"};

// How the whole run went, for the summary's head and the index.
struct RunFacts {
  std::string fingerprint;
  std::string options;
  double elapsed_seconds = 0.0;
  int runs = 1;
};

void write_summary(const fs::path& outdir, const std::string& stem,
                   const std::vector<Record>& records, const RunFacts& run) {
  json parts = json::array();
  int counts[3] = {0, 0, 0};
  for (const Record& record : records) {
    parts.push_back(to_json(record));
    counts[record.status == "ok" ? 0 : record.status == "skipped" ? 1 : 2]++;
  }
  const json summary = {
      {"options_fingerprint", run.fingerprint},
      {"options", run.options},
      {"elapsed_seconds", run.elapsed_seconds},
      {"counts", {{"ok", counts[0]}, {"skipped", counts[1]}, {"failed", counts[2]}}},
      {"parts", parts}};
  fs::create_directories(outdir);
  write_file_atomically(outdir / (stem + ".json"),
                        [&](std::ostream& out) { out << summary.dump(2) << '\n'; });
  write_file_atomically(outdir / (stem + ".csv"), [&](std::ostream& out) {
    out << "input,output,part,quantity,status,seconds";
    for (const char* key : kCsvFigures) out << ',' << key;
    out << ",code,error\n";
    const auto row = [&](const Record& record, const std::string& part, const std::string& quantity,
                         const std::string& status, const json& figures, const std::string& code,
                         const std::string& error) {
      out << csv_field(record.input) << ',' << csv_field(record.output) << ',' << csv_field(part)
          << ',' << quantity << ',' << status << ',' << record.seconds;
      for (const char* key : kCsvFigures) out << ',' << csv_field(figure_text(figures, key));
      out << ',' << csv_field(code) << ',' << csv_field(error) << '\n';
    };
    for (const Record& record : records) {
      if (record.products.empty()) {
        const bool made = record.status != "failed";
        row(record, made ? fs::path(record.input).stem().string() : "", made ? "1" : "",
            record.status, record.figures, record.code, record.error);
        continue;
      }
      // One row per part of an assembly, with the file it came from.
      for (const json& product : record.products) {
        const std::string status = product.value("status", "") == "ok" ? record.status : "failed";
        row(record, product.value("name", ""), std::to_string(product.value("quantity", 1)), status,
            product.value("figures", json::object()), product.value("code", ""),
            product.value("error", ""));
      }
    }
  });
}

// A worker that died mid-write leaves "<name>.tmp.<pid>.<n>" files behind; they are removed
// so a folder only ever holds complete outputs.
void remove_temporaries(const fs::path& folder, pid_t pid) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return;
  const std::string marker = pid > 0 ? ".tmp." + std::to_string(pid) + "." : ".tmp.";
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (entry.path().filename().string().find(marker) != std::string::npos)
      fs::remove(entry.path(), ec);
  }
}

bool up_to_date(const fs::path& input, const fs::path& folder, const BatchOptions& options,
                json* report) {
  fs::path report_path = folder / report_name(input);
  std::error_code ec;
  const fs::path stem = input.stem();
  if (fs::exists(report_path, ec)) {
    for (const char* ext : {".dxf", ".svg", ".html"}) {
      if (ext == std::string(".html") && !options.html) continue;
      if (!fs::exists(folder / (stem.string() + ext), ec)) return false;
    }
  } else {
    // An assembly: its cut list beside its parts' files (their reports say which).
    report_path = folder / stem / kAssemblyReport;
    if (!fs::exists(report_path, ec) || !fs::exists(folder / stem / kCutListCsv, ec)) return false;
    if (options.html && !fs::exists(folder / stem / kCutListPage, ec)) return false;
  }
  if (fs::last_write_time(report_path, ec) < fs::last_write_time(input, ec)) return false;
  try {
    std::ifstream in(report_path);
    *report = json::parse(in);
  } catch (const json::exception&) {
    return false;
  }
  return report->value("options_fingerprint", "") == options.options_fingerprint;
}

// An index row with a record's figures (or one of its assembly's parts') and status; its
// thumbnail from the report at `report` and its link to `page` when they exist, the link
// relative to `index_folder`. A report that cannot be read leaves the row without a thumbnail
// rather than the batch without an index.
IndexRow figures_row(const Record& record, const json& f, const std::string& status,
                     const fs::path& report, const fs::path& page, const fs::path& index_folder) {
  IndexRow row;
  row.status = status;
  row.seconds = record.seconds;
  const auto number = [&](const char* key) {
    return f.contains(key) && f[key].is_number() ? std::optional<double>(f[key].get<double>())
                                                 : std::nullopt;
  };
  if (f.contains("bbox_mm") && f["bbox_mm"].is_array() && f["bbox_mm"].size() == 2) {
    row.width_mm = f["bbox_mm"][0].get<double>();
    row.height_mm = f["bbox_mm"][1].get<double>();
  }
  row.thickness_mm = number("thickness_mm");
  if (f.contains("material") && f["material"].is_string()) row.material = f["material"];
  row.area_mm2 = number("area_mm2");
  if (number("outer_cut_mm") && number("inner_cut_mm"))
    row.cut_length_mm = *number("outer_cut_mm") + *number("inner_cut_mm");
  row.strain_rms_percent = number("strain_rms_percent");
  row.strain_max_percent = number("strain_max_percent");
  row.thinning_max_percent = number("thinning_max_percent");
  // A drawn blank's thinning is its forming's; its zones' shares are fractions.
  if (number("forming_thinning_max_percent")) {
    row.thinning_max_percent = number("forming_thinning_max_percent");
    row.thickening_max_percent = number("forming_thickening_max_percent");
    const auto percent = [](std::optional<double> v) {
      return v ? std::optional(100.0 * *v) : std::nullopt;
    };
    row.crack_percent = percent(number("forming_crack"));
    row.marginal_percent = percent(number("forming_marginal"));
  }
  if (number("bend_count")) row.bends = static_cast<int>(*number("bend_count"));
  if (number("warnings")) row.warnings = static_cast<int>(*number("warnings"));
  if (status == "failed") return row;
  row.quantity = 1;
  try {
    std::ifstream in(report);
    if (in) row.sketch = sketch_of_report(json::parse(in));
  } catch (const json::exception&) {
  } catch (const Error&) {
  }
  std::error_code ec;
  // Both absolute: an index folder not made yet has no canonical form to be relative to.
  if (fs::exists(page, ec))
    row.link = fs::relative(fs::absolute(page), fs::absolute(index_folder), ec).generic_string();
  return row;
}

// The index rows of a part from its summary record (the record's JSON, so keys a record may
// carry beyond Record's, an error code, show too): one, or one per part of an assembly. The
// thumbnails come from the reports and the links from the pages in `base`/<output>.
std::vector<IndexRow> index_rows(const json& part, const fs::path& base,
                                 const fs::path& index_folder) {
  const Record record = record_from_json(part);
  const fs::path folder = base / record.output;
  const std::string stem = fs::path(record.input).stem().string();
  if (record.products.empty()) {
    IndexRow row =
        figures_row(record, record.figures, record.status, folder / report_name(record.input),
                    folder / (stem + ".html"), index_folder);
    row.name = record.name();
    row.error = error_of_part(record);
    row.code =
        part.contains("code") && part["code"].is_string() ? part["code"].get<std::string>() : "";
    return {row};
  }
  std::vector<IndexRow> rows;
  for (const json& product : record.products) {
    const std::string name = product.value("name", "");
    const std::string status = product.value("status", "") == "ok" ? record.status : "failed";
    IndexRow row = figures_row(record, product.value("figures", json::object()), status,
                               folder / stem / (name + ".json"), folder / stem / (name + ".html"),
                               index_folder);
    row.name = record.name() + ": " + name;
    row.error = product.value("error", "");
    row.code = product.value("code", "");
    if (status != "failed") row.quantity = product.value("quantity", 1);
    rows.push_back(row);
  }
  return rows;
}

// index.html beside summary.json; index.shard-K-of-N.html beside a shard's summary.
fs::path index_path(const fs::path& outdir, const std::string& summary_name) {
  return outdir / ("index" + summary_name.substr(std::string("summary").size()) + ".html");
}

void write_index(const fs::path& outdir, const std::string& summary_name,
                 const std::vector<IndexRow>& rows, const RunFacts& run) {
  BatchFacts facts;
  facts.title = "blankflat batch: " + fs::weakly_canonical(outdir).filename().string();
  facts.elapsed_seconds = run.elapsed_seconds;
  facts.runs = run.runs;
  facts.options = run.options;
  write_batch_index(index_path(outdir, summary_name), rows, facts);
}

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_interrupt(int) { g_interrupted = 1; }

struct Worker {
  size_t index;
  int fd;
  Clock::time_point start;
  std::string output;
  bool timed_out = false;
};

// Appends what the worker has written so far (its pipe is non-blocking).
void drain(Worker& worker) {
  char buffer[65536];
  ssize_t n;
  while ((n = read(worker.fd, buffer, sizeof buffer)) > 0)
    worker.output.append(buffer, static_cast<size_t>(n));
}

double default_memory_limit_mb(int jobs) {
  const double pages = static_cast<double>(sysconf(_SC_PHYS_PAGES));
  const double page_size = static_cast<double>(sysconf(_SC_PAGE_SIZE));
  return pages * page_size / (1024.0 * 1024.0) / std::max(jobs, 1);
}

[[noreturn]] void run_worker(const BatchPart& part, const fs::path& folder,
                             const BatchOptions& options, double memory_mb, int fd,
                             const PartJob& job) {
  become_worker(options.verbose, memory_mb);
  json message;
  const json out_of_memory = {
      {"ok", false},
      {"code", code_name(ErrorCode::out_of_memory)},
      {"error", "ran out of memory (limit " + std::to_string(static_cast<long>(memory_mb)) +
                    " MB per worker): raise --max-memory or coarsen with --deflection"}};
  try {
    message = {{"ok", true}, {"report", job(part.input, folder)}};
  } catch (const std::bad_alloc&) {
    message = out_of_memory;
  } catch (const Error& e) {
    // Near the limit, a verdict on the part may be an allocation that failed unseen.
    message = e.of_the_input() && came_near_memory_limit() ? out_of_memory
                                                           : json{{"ok", false},
                                                                  {"refused", e.of_the_input()},
                                                                  {"code", code_name(e.code())},
                                                                  {"error", e.what()}};
  } catch (const std::exception& e) {
    message = {{"ok", false}, {"code", code_name(ErrorCode::crashed)}, {"error", e.what()}};
  }
  const std::string text = message.dump();
  size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = write(fd, text.data() + written, text.size() - written);
    if (n <= 0) break;
    written += static_cast<size_t>(n);
  }
  close(fd);
  _exit(message["ok"].get<bool>() ? 0 : 1);
}

void finish_worker(Worker& worker, int status, const std::vector<BatchPart>& parts,
                   const BatchOptions& options, pid_t pid, Record& record) {
  record.seconds = seconds_since(worker.start);
  const fs::path folder = options.outdir / parts[worker.index].key;
  json message;
  try {
    message = json::parse(worker.output);
  } catch (const json::exception&) {
    message = nullptr;
  }
  if (worker.timed_out) {
    record.status = "failed";
    record.error = "stopped after " + std::to_string(static_cast<long>(options.timeout_seconds)) +
                   " s (--timeout): the part is too big or its reader hangs; raise --timeout";
    record.code = code_name(ErrorCode::timeout);
  } else if (WIFSIGNALED(status) && g_interrupted &&
             (WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM)) {
    record.status.clear();  // stopped with the batch by the user: not finished, not failed
    remove_temporaries(folder, pid);
    return;
  } else if (WIFSIGNALED(status)) {
    record.status = "failed";
    record.error = "the worker crashed with " + signal_text(WTERMSIG(status)) +
                   " while processing the part: the file is probably malformed; re-export it";
    record.code = code_name(ErrorCode::crashed);
  } else if (message.is_object() && message.value("ok", false)) {
    record.status = "ok";
    record.figures = key_figures(message["report"]);
    record.products = product_figures(message["report"], folder, parts[worker.index].input);
  } else {
    record.status = "failed";
    record.error = message.is_object() ? message.value("error", "unknown error")
                                       : "the worker ended without a result (exit code " +
                                             std::to_string(WEXITSTATUS(status)) + ")";
    record.refused = message.is_object() && message.value("refused", false);
    record.code = message.is_object()
                      ? message.value("code", std::string(code_name(ErrorCode::crashed)))
                      : std::string(code_name(ErrorCode::crashed));
  }
  if (record.status == "failed") {
    // A worker that crashed or was stopped could not clear the part's earlier outputs.
    remove_temporaries(folder, pid);
    remove_part_outputs(folder, parts[worker.index].input.stem().string());
    remove_assembly_outputs(folder / parts[worker.index].input.stem(), {});
  }
}

}  // namespace

fs::path report_name(const fs::path& input) { return input.stem().string() + ".json"; }

std::vector<BatchPart> collect_parts(const std::vector<std::string>& inputs) {
  std::vector<BatchPart> parts;
  for (const std::string& input : inputs) {
    if (!input.empty() && input[0] == '@') {
      add_list(input.substr(1), parts);
    } else {
      add_input(input, {}, parts);
    }
  }
  std::sort(parts.begin(), parts.end(),
            [](const BatchPart& a, const BatchPart& b) { return a.key < b.key; });
  std::vector<BatchPart> unique;
  std::set<fs::path> files;  // each file once, though a folder and a list both name it
  for (const BatchPart& part : parts) {
    std::error_code ec;
    if (part.missing_from.empty() && !files.insert(fs::weakly_canonical(part.input, ec)).second)
      continue;
    if (!unique.empty() && unique.back().key == part.key) {
      if (fs::equivalent(unique.back().input, part.input, ec)) continue;
      throw Error("batch inputs '" + unique.back().input.string() + "' and '" +
                      part.input.string() + "' would both write to '" + part.key.string() +
                      "': rename one or run them apart",
                  ErrorCode::bad_option);
    }
    unique.push_back(part);
  }
  if (unique.empty())
    throw Error("no STEP or IGES parts found in the batch inputs", ErrorCode::unreadable);
  return unique;
}

std::vector<BatchPart> shard_parts(const std::vector<BatchPart>& parts, int k, int n) {
  if (n < 1 || k < 1 || k > n) {
    throw Error("--shard " + std::to_string(k) + "/" + std::to_string(n) +
                    " is out of range: use K/N with 1 <= K <= N",
                ErrorCode::bad_option);
  }
  std::vector<BatchPart> slice;
  for (size_t i = static_cast<size_t>(k - 1); i < parts.size(); i += static_cast<size_t>(n)) {
    slice.push_back(parts[i]);
  }
  return slice;
}

namespace {

// The parts earlier summaries in outdir record with these options, by output key, with the
// time of the summary that says so (this run's own summary name first).
std::map<std::string, std::pair<Record, fs::file_time_type>> earlier_records(
    const BatchOptions& options) {
  std::map<std::string, std::pair<Record, fs::file_time_type>> earlier;
  for (const std::string& name : {options.summary_name, std::string("summary")}) {
    const fs::path path = options.outdir / (name + ".json");
    std::error_code ec;
    const fs::file_time_type written = fs::last_write_time(path, ec);
    if (ec) continue;
    json summary;
    try {
      std::ifstream in(path);
      summary = json::parse(in);
    } catch (const json::exception&) {
      continue;  // a damaged summary only means the parts are redone
    }
    if (summary.value("options_fingerprint", "") != options.options_fingerprint) continue;
    for (const json& part : summary.value("parts", json::array())) {
      const Record record = record_from_json(part);
      earlier.emplace(record.output, std::pair(record, written));
    }
  }
  return earlier;
}

}  // namespace

namespace {

// Holds `OUT/.<summary name>.lock` (flock) while the batch runs, so a second batch writing the
// same summary into the same folder is refused; shards write summaries of their own and run
// side by side. The kernel releases the lock when the batch and its workers end, however.
class OutputLock {
 public:
  explicit OutputLock(const BatchOptions& options) {
    fs::create_directories(options.outdir);
    const fs::path path = options.outdir / ("." + options.summary_name + ".lock");
    fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      throw Error("cannot write into '" + options.outdir.string() + "': " + std::strerror(errno),
                  ErrorCode::write_failed);
    }
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      char holder[512] = {};
      const ssize_t n = pread(fd_, holder, sizeof holder - 1, 0);
      std::string who = n > 0 ? std::string(holder, static_cast<size_t>(n)) : "another batch";
      while (!who.empty() && who.back() == '\n') who.pop_back();
      close(fd_);
      throw Error("'" + options.outdir.string() + "' is being written by " + who +
                      ": wait for it to end, or give this batch another -o",
                  ErrorCode::bad_option);
    }
    const std::string me = "the batch of process " + std::to_string(getpid());
    if (ftruncate(fd_, 0) == 0) {
      [[maybe_unused]] const ssize_t written = pwrite(fd_, me.data(), me.size(), 0);
    }
  }
  ~OutputLock() { close(fd_); }
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace

int run_batch(const std::vector<BatchPart>& parts, const BatchOptions& options,
              const PartJob& job) {
  const OutputLock lock(options);
  const auto started = Clock::now();
  const int jobs = options.jobs > 0
                       ? options.jobs
                       : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const double memory_mb =
      options.max_memory_mb > 0 ? options.max_memory_mb : default_memory_limit_mb(jobs);
  std::vector<Record> records(parts.size());
  Progress progress(parts.size(), options.quiet);
  std::vector<size_t> pending;
  const auto earlier_runs = earlier_records(options);
  const bool repeat_refusals = !options.force && !options.retry_failed;
  for (size_t i = 0; i < parts.size(); ++i) {
    records[i].input = parts[i].input.string();
    records[i].output = parts[i].key.string();
    const fs::path folder = options.outdir / parts[i].key;
    json report;
    std::error_code ec;
    const auto earlier = earlier_runs.find(records[i].output);
    const Record* before = earlier == earlier_runs.end() ? nullptr : &earlier->second.first;
    if (!parts[i].missing_from.empty()) {
      records[i].status = "failed";
      records[i].code = code_name(ErrorCode::unreadable);
      records[i].refused = true;
      records[i].error = "'" + parts[i].input.string() + "', named in " + parts[i].missing_from +
                         ", does not exist: check the path";
      remove_part_outputs(folder, parts[i].input.stem().string());
      progress.part_done(records[i].name(), records[i].status, error_of_part(records[i]), 0.0);
    } else if (!options.force && up_to_date(parts[i].input, folder, options, &report)) {
      // Complete; but for a part page that this run, writing none, would leave stale.
      if (!options.html) fs::remove(folder / (parts[i].input.stem().string() + ".html"), ec);
      records[i].status = "skipped";
      records[i].figures = key_figures(report);
      records[i].products = product_figures(report, folder, parts[i].input);
      // The seconds of the run that made it, as the earlier summary has them.
      if (before != nullptr && before->status != "failed") records[i].seconds = before->seconds;
      progress.part_done(records[i].name(), records[i].status, "", records[i].seconds);
    } else if (repeat_refusals && before != nullptr && before->status == "failed" &&
               before->refused && before->input == records[i].input &&
               fs::last_write_time(parts[i].input, ec) <= earlier->second.second && !ec) {
      records[i] = *before;  // the same file and options: the same refusal
      progress.part_done(records[i].name(), records[i].status, error_of_part(records[i]), 0.0);
    } else {
      pending.push_back(i);
    }
  }
  std::reverse(pending.begin(), pending.end());  // pop_back takes parts in sorted order

  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  std::map<pid_t, Worker> workers;
  while ((!pending.empty() || !workers.empty()) && !g_interrupted) {
    while (!pending.empty() && static_cast<int>(workers.size()) < jobs) {
      const size_t index = pending.back();
      pending.pop_back();
      const fs::path folder = options.outdir / parts[index].key;
      remove_temporaries(folder, 0);
      int fds[2];
      if (pipe(fds) != 0)
        throw Error("cannot start a worker process: " + std::string(std::strerror(errno)));
      const pid_t pid = fork();
      if (pid < 0)
        throw Error("cannot start a worker process: " + std::string(std::strerror(errno)));
      if (pid == 0) {
        close(fds[0]);
        run_worker(parts[index], folder, options, memory_mb, fds[1], job);
      }
      close(fds[1]);
      fcntl(fds[0], F_SETFL, O_NONBLOCK);
      workers.emplace(pid, Worker{index, fds[0], Clock::now(), {}});
    }

    std::vector<pollfd> fds;
    for (const auto& [pid, worker] : workers) fds.push_back({worker.fd, POLLIN, 0});
    poll(fds.data(), fds.size(), 100);
    for (auto& [pid, worker] : workers) {
      drain(worker);
      if (options.timeout_seconds > 0 && !worker.timed_out &&
          seconds_since(worker.start) > options.timeout_seconds) {
        worker.timed_out = true;
        kill(pid, SIGKILL);
      }
    }
    for (auto it = workers.begin(); it != workers.end();) {
      int status = 0;
      const pid_t pid = it->first;
      if (waitpid(pid, &status, WNOHANG) != pid) {
        ++it;
        continue;
      }
      Worker& worker = it->second;
      drain(worker);
      close(worker.fd);
      Record& record = records[worker.index];
      finish_worker(worker, status, parts, options, pid, record);
      progress.part_done(record.name(), record.status, error_of_part(record), record.seconds);
      it = workers.erase(it);
    }
    progress.tick();
  }

  if (g_interrupted) {
    for (auto& [pid, worker] : workers) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
      close(worker.fd);
      remove_temporaries(options.outdir / parts[worker.index].key, pid);
    }
    // The summary of what finished, so a rerun repeats its refusals and does only the rest.
    std::erase_if(records, [](const Record& r) { return r.status.empty(); });
  }
  progress.finish();
  const RunFacts run{.fingerprint = options.options_fingerprint,
                     .options = options.options_text,
                     .elapsed_seconds = seconds_since(started)};
  write_summary(options.outdir, options.summary_name, records, run);
  if (options.html) {
    std::vector<IndexRow> rows;
    for (const Record& record : records) {
      for (IndexRow& row : index_rows(to_json(record), options.outdir, options.outdir))
        rows.push_back(std::move(row));
    }
    write_index(options.outdir, options.summary_name, rows, run);
  } else {
    std::error_code ec;  // an earlier run's index would link pages this run does not write
    fs::remove(index_path(options.outdir, options.summary_name), ec);
  }
  if (g_interrupted) {
    throw Error(fmt::format("interrupted: {} of {} parts finished, their outputs complete (see "
                            "{}); run the same command again to do the rest",
                            records.size(), parts.size(),
                            (options.outdir / (options.summary_name + ".csv")).string()),
                ErrorCode::interrupted);
  }
  if (!options.quiet) {
    std::fprintf(stderr, "%s; see %s\n", counts_line(records).c_str(),
                 (options.outdir / (options.summary_name + ".csv")).string().c_str());
  }
  return std::any_of(records.begin(), records.end(), failed_in) ? 1 : 0;
}

int merge_summaries(const std::vector<fs::path>& folders, const fs::path& outdir,
                    std::vector<fs::path>* merged_files, std::string* counts, bool html) {
  // each part's record and the folder it lies in
  std::map<std::string, std::pair<json, fs::path>> merged;
  std::vector<fs::path> read;
  std::string fingerprint;
  std::set<std::string> fingerprints, options;
  double elapsed = 0.0;
  for (const fs::path& folder : folders) {
    if (!fs::is_directory(folder))
      throw Error("summary folder '" + folder.string() + "' does not exist", ErrorCode::unreadable);
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(folder)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("summary.shard-", 0) == 0 && entry.path().extension() == ".json") {
        files.push_back(entry.path());
      }
    }
    if (files.empty() && fs::exists(folder / "summary.json"))
      files.push_back(folder / "summary.json");
    std::sort(files.begin(), files.end());
    read.insert(read.end(), files.begin(), files.end());
    for (const fs::path& file : files) {
      json summary;
      try {
        std::ifstream in(file);
        summary = json::parse(in);
      } catch (const json::exception&) {
        throw Error("summary file '" + file.string() + "' is not valid JSON: rerun that shard",
                    ErrorCode::damaged_file);
      }
      fingerprints.insert(summary.value("options_fingerprint", ""));
      fingerprint = summary.value("options_fingerprint", "");
      options.insert(summary.value("options", ""));
      elapsed += summary.value("elapsed_seconds", 0.0);
      for (const json& part : summary.value("parts", json::array())) {
        merged[part.value("output", "")] = {part, folder};
      }
    }
  }
  if (merged.empty())
    throw Error("no summary files found: run 'blankflat batch' into those folders first",
                ErrorCode::unreadable);
  if (fingerprints.size() > 1) fingerprint = "mixed";
  std::string options_text;
  for (const std::string& text : options)
    options_text += (options_text.empty() ? "" : " | ") + text;
  if (options.size() > 1) options_text = "mixed: " + options_text;
  const RunFacts run{.fingerprint = fingerprint,
                     .options = options_text,
                     .elapsed_seconds = elapsed,
                     .runs = static_cast<int>(read.size())};
  std::vector<Record> records;
  std::vector<IndexRow> rows;
  for (const auto& [key, part] : merged) {
    records.push_back(record_from_json(part.first));
    if (!html) continue;
    for (IndexRow& row : index_rows(part.first, part.second, outdir))
      rows.push_back(std::move(row));
  }
  write_summary(outdir, "summary", records, run);
  std::error_code ec;
  if (html)
    write_index(outdir, "summary", rows, run);
  else
    fs::remove(index_path(outdir, "summary"), ec);

  write_file_atomically(outdir / "summary.txt", [&](std::ostream& out) {
    out << counts_line(records) << "\n\n";
    for (const Record& record : records) {
      out << (record.status == "failed" ? "FAILED "
              : record.status == "ok"   ? "ok     "
                                        : "skipped")
          << "  " << record.name();
      if (record.figures.contains("area_mm2"))
        out << "  area " << figure_text(record.figures, "area_mm2") << " mm2";
      if (record.figures.contains("strain_rms_percent")) {
        out << "  strain rms " << figure_text(record.figures, "strain_rms_percent") << " %";
      }
      if (!record.error.empty()) out << "\n            " << record.error;
      out << '\n';
    }
  });
  merged_files->insert(merged_files->end(), read.begin(), read.end());
  *counts = counts_line(records);
  return std::any_of(records.begin(), records.end(), failed_in) ? 1 : 0;
}

}  // namespace blankflat::app
