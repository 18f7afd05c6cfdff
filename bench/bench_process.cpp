// The whole program as a user runs it: `blankflat flatten PART -o OUT` per part, or one
// `blankflat batch FOLDER -o OUT -j 2`, each a fresh process, timed by the wall clock with the
// peak resident memory of the process and its children (the reader and the workers).
//
//   bench_process BLANKFLAT [--runs N] PART...          one line per part: median seconds, MB
//   bench_process BLANKFLAT [--runs N] --batch FOLDER   median seconds and parts a minute
//
// Prints JSON lines. Outputs go to a fresh temporary folder per run, removed afterwards.

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "mesh/file_kinds.hpp"

namespace fs = std::filesystem;

namespace {

struct Run {
  double seconds = 0.0;
  double peak_mb = 0.0;
  int exit_code = -1;
};

// Runs `args` in a child with stdout and stderr to /dev/null, from a go-between process whose
// RUSAGE_CHILDREN then holds the peak of that run alone (the largest of the program and every
// process it waited for: the reader, the workers).
Run run(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  int fds[2];
  if (pipe(fds) != 0) return {};
  const auto start = std::chrono::steady_clock::now();
  const pid_t between = fork();
  if (between == 0) {
    close(fds[0]);
    const pid_t pid = fork();
    if (pid == 0) {
      std::FILE* null = std::fopen("/dev/null", "w");
      if (null != nullptr) {
        dup2(fileno(null), 1);
        dup2(fileno(null), 2);
      }
      execv(argv[0], argv.data());
      _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    rusage children{};
    getrusage(RUSAGE_CHILDREN, &children);
    const long reply[2] = {children.ru_maxrss, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
    if (write(fds[1], reply, sizeof reply) != static_cast<ssize_t>(sizeof reply)) _exit(1);
    _exit(0);
  }
  close(fds[1]);
  long reply[2] = {0, -1};
  const bool got = read(fds[0], reply, sizeof reply) == static_cast<ssize_t>(sizeof reply);
  close(fds[0]);
  waitpid(between, nullptr, 0);
  Run r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.peak_mb = got ? static_cast<double>(reply[0]) / 1024.0 : 0.0;
  r.exit_code = got ? static_cast<int>(reply[1]) : -1;
  return r;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

int count_inputs(const fs::path& folder) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(folder)) n += blankflat::is_cad_file(e.path());
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_process BLANKFLAT [--runs N] PART... | --batch FOLDER\n");
    return 2;
  }
  const std::string exe = fs::absolute(argv[1]).string();
  int runs = 5;
  std::vector<std::string> parts;
  std::string batch;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) {
      runs = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--batch" && i + 1 < argc) {
      batch = argv[++i];
    } else {
      parts.push_back(a);
    }
  }
  const fs::path scratch =
      fs::temp_directory_path() / ("bench_process." + std::to_string(getpid()));
  const auto measure = [&](const std::vector<std::string>& command_without_output) {
    std::vector<double> seconds, peaks;
    int code = 0;
    for (int r = 0; r < runs; ++r) {
      fs::remove_all(scratch);
      std::vector<std::string> command = command_without_output;
      command.push_back("-o");
      command.push_back(scratch.string());
      const Run one = run(command);
      seconds.push_back(one.seconds);
      peaks.push_back(one.peak_mb);
      code = std::max(code, one.exit_code);
    }
    fs::remove_all(scratch);
    return std::tuple(median(seconds), median(peaks), code);
  };
  if (!batch.empty()) {
    const auto [seconds, peak, code] = measure({exe, "-q", "batch", batch, "-j", "2", "--force"});
    const int inputs = count_inputs(batch);
    std::printf("%s\n", nlohmann::json{{"batch", batch},
                                       {"parts", inputs},
                                       {"seconds", seconds},
                                       {"parts_per_minute", 60.0 * inputs / seconds},
                                       {"peak_mb", peak},
                                       {"exit_code", code},
                                       {"runs", runs}}
                            .dump()
                            .c_str());
  }
  for (const std::string& part : parts) {
    const auto [seconds, peak, code] = measure({exe, "-q", "flatten", part});
    std::printf("%s\n", nlohmann::json{{"part", fs::path(part).filename().string()},
                                       {"seconds", seconds},
                                       {"peak_mb", peak},
                                       {"exit_code", code},
                                       {"runs", runs}}
                            .dump()
                            .c_str());
  }
  return 0;
}
