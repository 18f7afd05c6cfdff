#include "batch_summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "pipeline.hpp"

namespace blankflat::app {

namespace fs = std::filesystem;
using nlohmann::json;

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

bool failed_in(const Record& record) {
  return record.status == "failed" ||
         std::any_of(record.products.begin(), record.products.end(),
                     [](const json& product) { return product.value("status", "") == "failed"; });
}

std::string counts_line(const std::vector<Record>& records) {
  int ok = 0, skipped = 0, failed = 0;
  for (const Record& record : records)
    ++(record.status == "ok" ? ok : record.status == "skipped" ? skipped : failed);
  return std::to_string(records.size()) + " parts: " + std::to_string(ok) + " ok, " +
         std::to_string(skipped) + " skipped, " + std::to_string(failed) + " failed";
}

std::string error_of_part(const Record& record) {
  const std::string prefix = record.input + ": ";
  return record.error.rfind(prefix, 0) == 0 ? record.error.substr(prefix.size()) : record.error;
}

namespace {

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

}  // namespace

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

fs::path report_name(const fs::path& input) { return input.stem().string() + ".json"; }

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
