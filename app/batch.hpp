#pragma once
// Batch runs: many parts, each in its own worker process, resumable and shardable.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace blankflat::app {

/// One part of a batch: where it is read from and where its outputs go under OUTDIR.
struct BatchPart {
  std::filesystem::path input;
  /// Relative output folder: <folder name>/<path inside the folder, the extension joined by '_'>
  /// (cad/brackets/part_step for cad/brackets/part.step).
  std::filesystem::path key;
  /// For a part an @list names that does not exist: where ("parts.txt line 3"); it is recorded
  /// as unreadable without running.
  std::string missing_from;
};

/// Expands files, folders (searched recursively for STEP/IGES) and @list files (one path per
/// line, '#' comments, relative paths taken from the list's folder) into parts sorted by key,
/// each file once however many inputs name it (the first key wins). A list's entry that does
/// not exist is a part with missing_from set. Throws Error for a missing input on the command
/// line, an unreadable or empty list, or two files with the same key.
std::vector<BatchPart> collect_parts(const std::vector<std::string>& inputs);

/// The k-th (1-based) of n deterministic slices of `parts`: every n-th part from the k-th on,
/// so slices are balanced and together cover the list exactly once.
std::vector<BatchPart> shard_parts(const std::vector<BatchPart>& parts, int k, int n);

/// Does the work of one part in the worker process: writes the outputs into the folder it is
/// given and returns the report's key figures. Throws Error (or anything) on failure.
using PartJob = std::function<nlohmann::json(const std::filesystem::path& input,
                                             const std::filesystem::path& outdir)>;

struct BatchOptions {
  std::filesystem::path outdir;
  int jobs = 0;                  ///< worker processes; 0 = number of cores
  double timeout_seconds = 0.0;  ///< per part; 0 = no limit
  double max_memory_mb = 0.0;    ///< address-space limit per worker; 0 = physical memory / jobs
  bool force = false;            ///< redo parts whose outputs are up to date, and refused parts
  /// Redo parts an earlier run refused for a reason of their own (not a crash, timeout or
  /// out-of-memory, which are always redone).
  bool retry_failed = false;
  bool quiet = false;
  bool verbose = false;
  std::string options_fingerprint;  ///< identifies the flatten options; a change redoes parts
  std::string options_text;  ///< the options as given, kept in the summary and shown in the index
  std::string summary_name = "summary";  ///< file name stem of summary.json / summary.csv
  /// Write the index page (index.html; a shard's index.shard-K-of-N.html) over the parts' pages,
  /// and count a part without its <stem>.html as not up to date (the job writes the pages).
  bool html = true;
};

/// Runs `job` for every part in worker processes and writes the summary files into outdir.
/// A part that fails, crashes, hangs past the timeout or runs out of memory is recorded as
/// failed and the batch goes on. A rerun skips parts whose outputs are up to date, and repeats
/// the record of parts an earlier summary in outdir (this run's, or summary.json) shows refused
/// by `job` (an Error) with the same options, unless the part changed since. The summary keeps
/// the run's elapsed seconds and options; with `html` the index page is written beside it.
/// Returns 0 when no part (nor any part of an assembly) failed, 1 otherwise. Throws Error when
/// another batch is writing the same summary into outdir (it holds the lock file
/// .<summary name>.lock there; shards have summaries of their own).
int run_batch(const std::vector<BatchPart>& parts, const BatchOptions& options, const PartJob& job);

/// Merges the summary files (summary*.json) found in `folders` into one summary.json,
/// summary.csv and summary.txt in `outdir` (with `html` also index.html, linking each part's
/// page where it lies), and tells which files it read and the parts' counts ("5 parts: 2 ok,
/// 2 skipped, 1 failed"). The merged elapsed time is the summaries' times added. Returns 0
/// when no part failed, 1 otherwise.
int merge_summaries(const std::vector<std::filesystem::path>& folders,
                    const std::filesystem::path& outdir,
                    std::vector<std::filesystem::path>* merged_files, std::string* counts,
                    bool html = true);

/// Where the report of a part lives, relative to its output folder: `<stem>.json`.
std::filesystem::path report_name(const std::filesystem::path& input);

}  // namespace blankflat::app
