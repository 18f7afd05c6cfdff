#pragma once
// Internal to app/: a batch's records of its parts and the files made of them (summary.json,
// .csv and .txt, the index page). batch.cpp runs the parts; this is what it writes of them.

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "batch.hpp"
#include "export/html.hpp"

namespace blankflat::app {

/// What the summary keeps of a part's report, so scripts can sort and filter parts.
nlohmann::json key_figures(const nlohmann::json& report);

/// The rows of an assembly's parts: each developed part's key figures from its own report in
/// `folder`/<stem>/ (where flatten_assembly wrote it), or why it failed. Empty for a single
/// part.
nlohmann::json product_figures(const nlohmann::json& report, const std::filesystem::path& folder,
                               const std::filesystem::path& input);

/// One part's line of the summary.
struct Record {
  std::string input;
  std::string output;
  std::string status;  // ok, failed, skipped
  std::string error;
  std::string code;      // a failed part's ErrorCode, by code_name()
  bool refused = false;  // failed with an Error of the part's own: the same again on a rerun
  double seconds = 0.0;
  nlohmann::json figures = nlohmann::json::object();
  /// An assembly's parts (flatten_assembly): {name, quantity, status, error, code, figures},
  /// each a row of the summary and the index of its own.
  nlohmann::json products = nlohmann::json::array();
  /// The part as a user names it: its output folder's parent and its file name (cad/a.step).
  std::string name() const {
    return (std::filesystem::path(output).parent_path() / std::filesystem::path(input).filename())
        .string();
  }
};

nlohmann::json to_json(const Record& record);
Record record_from_json(const nlohmann::json& part);

/// The part failed, or one of its assembly's parts did (whose blank the others' do not
/// replace).
bool failed_in(const Record& record);

/// "5 parts: 2 ok, 2 skipped, 1 failed": the statuses as the files write them.
std::string counts_line(const std::vector<Record>& records);

/// The error without the part's path in front, for lines that name the part already.
std::string error_of_part(const Record& record);

/// How the whole run went, for the summary's head and the index.
struct RunFacts {
  std::string fingerprint;
  std::string options;
  double elapsed_seconds = 0.0;
  int runs = 1;
};

/// Writes `stem`.json, .csv and .txt into outdir.
void write_summary(const std::filesystem::path& outdir, const std::string& stem,
                   const std::vector<Record>& records, const RunFacts& run);

/// The index rows of a part from its summary record (the record's JSON, so keys a record may
/// carry beyond Record's, an error code, show too): one, or one per part of an assembly. The
/// thumbnails come from the reports and the links from the pages in `base`/<output>.
std::vector<IndexRow> index_rows(const nlohmann::json& part, const std::filesystem::path& base,
                                 const std::filesystem::path& index_folder);

/// index.html beside summary.json; index.shard-K-of-N.html beside a shard's summary.
std::filesystem::path index_path(const std::filesystem::path& outdir,
                                 const std::string& summary_name);

/// Writes the index page of `rows` for the summary `summary_name` in outdir.
void write_index(const std::filesystem::path& outdir, const std::string& summary_name,
                 const std::vector<IndexRow>& rows, const RunFacts& run);

/// The parts earlier summaries in outdir record with these options, by output key, with the
/// time of the summary that says so (this run's own summary name first).
std::map<std::string, std::pair<Record, std::filesystem::file_time_type>> earlier_records(
    const BatchOptions& options);

}  // namespace blankflat::app
