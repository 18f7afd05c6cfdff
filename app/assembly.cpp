#include "assembly.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <fstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "export/cut_list.hpp"
#include "export/html.hpp"
#include "export/report.hpp"

namespace blankflat::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::optional<double> number_at(const json& report, const char* section, const char* key) {
  if (!report.contains(section) || !report[section].contains(key) ||
      !report[section][key].is_number())
    return std::nullopt;
  return report[section][key].get<double>();
}

std::optional<int> count_at(const json& report, const char* section, const char* key) {
  const std::optional<double> value = number_at(report, section, key);
  return value ? std::optional<int>(static_cast<int>(*value)) : std::nullopt;
}

// The cut list's row of a part developed, from its report.
void fill_from_report(CutListPart& row, const json& report) {
  row.thickness_mm = number_at(report, "cut_list", "thickness_mm");
  row.area_mm2 = number_at(report, "cut_list", "area_mm2");
  row.mass_kg = number_at(report, "cut_list", "mass_kg");
  row.holes = count_at(report, "cut_list", "holes");
  row.bends = count_at(report, "cut_list", "bends");
  const std::optional<double> outer = number_at(report, "cut_list", "outer_cut_mm");
  const std::optional<double> inner = number_at(report, "cut_list", "inner_cut_mm");
  if (outer && inner) row.cut_length_mm = *outer + *inner;
  const json& box = report["blank"]["bbox_mm"];
  if (box.is_array() && box.size() == 2) {
    row.width_mm = box[0].get<double>();
    row.height_mm = box[1].get<double>();
  }
}

IndexRow index_row(const CutListPart& part, const json& report, double seconds) {
  IndexRow row;
  row.name = part.name;
  row.status = part.status;
  row.error = part.note;
  row.seconds = seconds;
  row.quantity = part.quantity;
  row.thickness_mm = part.thickness_mm;
  row.width_mm = part.width_mm;
  row.height_mm = part.height_mm;
  row.area_mm2 = part.area_mm2;
  row.cut_length_mm = part.cut_length_mm;
  row.bends = part.bends;
  row.material = part.material;
  if (report.is_null()) return row;
  row.strain_rms_percent = number_at(report, "distortion", "strain_rms_percent");
  row.strain_max_percent = number_at(report, "distortion", "strain_max_percent");
  row.thinning_max_percent = number_at(report, "distortion", "thinning_max_percent");
  row.warnings = static_cast<int>(report.value("warnings", json::array()).size());
  row.sketch = sketch_of_report(report);
  row.link = part.name + ".html";
  return row;
}

}  // namespace

json flatten_assembly(const fs::path& input, CadParts& parts, const fs::path& outdir,
                      const PartOptions& options,
                      const std::function<void(const std::string&)>& status) {
  const fs::path folder = outdir / input.stem();
  CutList list;
  std::vector<IndexRow> rows;
  json part_rows = json::array();
  std::vector<std::string> written;
  for (CadPart& part : parts.parts) {
    json row = part_json(part);
    CutListPart cut;
    cut.name = part.name;
    cut.product = part.product;
    cut.material = part.material;
    cut.quantity = part.quantity;
    json report;
    const double tessellate_seconds = part.sheet.tessellate_seconds;
    double seconds = 0.0;
    if (part.error.empty()) {
      const auto started = std::chrono::steady_clock::now();
      try {
        const auto tell = [&](const std::string& what) {
          if (status) status(part.name + ": " + what);
        };
        report = develop_sheet(input, part.name, std::move(part.sheet), folder, options, row, tell);
        row["status"] = "ok";
        row["report"] = part.name + ".json";
        cut.status = "ok";
        fill_from_report(cut, report);
        written.push_back(part.name);
      } catch (const Error& e) {
        part.error = e.what();
        part.error_code = e.code();
      }
      seconds = tessellate_seconds +
                std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    }
    if (!part.error.empty()) {
      row["status"] = "failed";
      row["error"] = part.error;
      row["code"] = code_name(part.error_code);
      cut.status = "failed";
      cut.note = part.error;
    }
    rows.push_back(index_row(cut, report, seconds));
    part_rows.push_back(row);
    list.parts.push_back(cut);
  }
  json skipped = json::array();
  for (const SkippedBody& body : parts.skipped) {
    skipped.push_back({{"name", body.name},
                       {"product", body.product.empty() ? json(nullptr) : json(body.product)},
                       {"bodies", body.bodies},
                       {"reason", body.reason}});
    list.skipped.push_back(
        {body.name, body.product, static_cast<int>(body.bodies.size()), body.reason});
  }
  json totals = json::array();
  BatchFacts facts{.title = "blankflat assembly: " + input.filename().string(),
                   .elapsed_seconds = 0.0,
                   .runs = 1,
                   .options = {},
                   .run_figures = false,
                   .totals = thickness_totals(list),
                   .skipped = list.skipped};
  for (const ThicknessTotal& total : facts.totals) {
    totals.push_back({{"thickness_mm", total.thickness_mm},
                      {"pieces", total.pieces},
                      {"area_mm2", total.area_mm2},
                      {"mass_kg", total.mass_kg ? json(*total.mass_kg) : json(nullptr)}});
  }
  const json report = {
      {"input", input.string()},
      {"options_fingerprint", options.options_fingerprint},
      {"assembly", {{"parts", part_rows}, {"skipped", skipped}, {"totals", totals}}},
      {"warnings", parts.warnings},
      {"timings", {{"read_seconds", parts.read_seconds}}}};
  fs::create_directories(folder);
  write_cut_list_csv(folder / kCutListCsv, list);
  if (options.html_page) write_batch_index(folder / kCutListPage, rows, facts);
  write_report(folder / kAssemblyReport, report);
  std::vector<std::string> keep = written;
  keep.push_back("cutlist");
  remove_assembly_outputs(folder, keep);
  if (!options.html_page) {
    std::error_code ec;
    fs::remove(folder / kCutListPage, ec);
  }
  return report;
}

void remove_assembly_outputs(const fs::path& folder, const std::vector<std::string>& keep) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return;
  std::vector<fs::path> ours;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    for (const PartOutput& output : kPartOutputs) {
      const std::string end = output.suffix;
      if (name.size() <= end.size() || name.compare(name.size() - end.size(), end.size(), end) != 0)
        continue;
      const std::string stem = name.substr(0, name.size() - end.size());
      if (std::find(keep.begin(), keep.end(), stem) == keep.end()) ours.push_back(entry.path());
      break;
    }
    if (name == kCutListCsv && std::find(keep.begin(), keep.end(), "cutlist") == keep.end())
      ours.push_back(entry.path());
  }
  for (const fs::path& path : ours) fs::remove(path, ec);
  fs::remove(folder, ec);  // only when nothing else is left in it
}

}  // namespace blankflat::app
