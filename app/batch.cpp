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
#include <thread>

#include "assembly.hpp"
#include "batch_summary.hpp"
#include "core/child_process.hpp"
#include "core/error.hpp"
#include "export/html.hpp"
#include "pipeline.hpp"
#include "progress.hpp"

namespace blankflat::app {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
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
    for (const PartOutput& output : kPartOutputs) {
      const bool wanted = output.always || (output.file == &PartFiles::html && options.html);
      if (wanted && !fs::exists(folder / (stem.string() + output.suffix), ec)) return false;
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

}  // namespace blankflat::app
