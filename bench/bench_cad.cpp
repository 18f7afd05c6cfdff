// Reading and tessellating CAD parts with the default options: seconds and peak memory
// (median of several runs, each in a fresh child process so peak memory is its own), in this
// process (load_parts) and in a reader process of its own as the command line reads
// (load_parts_isolated), so the cost of the isolation shows as a ratio of the two.
//
//   bench_cad [runs] [file ...]   (default: the largest sample and the largest real part)

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "cad/isolated_read.hpp"
#include "core/error.hpp"

namespace fs = std::filesystem;

namespace {

fs::path largest(const fs::path& dir, bool cad_only) {
  fs::path best;
  std::uintmax_t size = 0;
  if (!fs::is_directory(dir)) return best;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    const bool cad = ext == ".step" || ext == ".stp" || ext == ".igs" || ext == ".iges";
    if (!entry.is_regular_file() || (cad_only && !cad)) continue;
    if (entry.path().filename() == "occt_msb_on_open_shell.step")
      continue;  // crashes OpenCASCADE 7.6
    if (entry.file_size() > size) size = entry.file_size(), best = entry.path();
  }
  return best;
}

struct Run {
  double seconds = 0.0;
  double peak_mb = 0.0;
  int triangles = 0;
  bool ok = false;
};

// One run in a child process: wall time and triangle count come back through a pipe,
// peak resident memory from the child's rusage (for an isolated run, the larger of the
// child's and its reader's).
Run run_once(const fs::path& file, bool isolated) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    Run r;
    const auto start = std::chrono::steady_clock::now();
    try {
      const blankflat::CadParts parts =
          isolated ? blankflat::load_parts_isolated(file) : blankflat::load_parts(file);
      for (const blankflat::CadPart& part : parts.parts)
        r.triangles += part.sheet.mesh.triangle_count();
      r.ok = true;
    } catch (const blankflat::Error&) {
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (write(fds[1], &r, sizeof r) != sizeof r) _exit(1);
    _exit(0);
  }
  close(fds[1]);
  Run r;
  const bool got = read(fds[0], &r, sizeof r) == sizeof r;
  close(fds[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  if (!got) return {};
  r.peak_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  std::vector<fs::path> files;
  for (int i = 2; i < argc; ++i) files.emplace_back(argv[i]);
  if (files.empty()) {
    const fs::path source = fs::path(__FILE__).parent_path().parent_path();
    for (const fs::path& f : {largest(source / "samples", true),
                              largest(source / ".." / "shared" / "data" / "cad", true)}) {
      if (!f.empty()) files.push_back(f);
    }
  }
  std::printf("%-34s %6s %10s %12s %12s %7s %10s %10s\n", "file", "runs", "triangles",
              "in-process s", "isolated s", "ratio", "peak MB", "isol. MB");
  std::fflush(stdout);  // children must not inherit unflushed output
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  for (const fs::path& file : files) {
    std::vector<double> seconds[2], memory[2];
    int triangles = 0;
    for (int i = 0; i < runs; ++i) {
      for (const bool isolated : {false, true}) {
        const Run r = run_once(file, isolated);
        if (!r.ok) continue;
        seconds[isolated].push_back(r.seconds);
        memory[isolated].push_back(r.peak_mb);
        triangles = r.triangles;
      }
    }
    if (seconds[0].empty() || seconds[1].empty()) {
      std::printf("%-34s failed\n", file.filename().string().c_str());
      continue;
    }
    const double here = median(seconds[0]);
    const double there = median(seconds[1]);
    std::printf("%-34s %6zu %10d %12.3f %12.3f %7.3f %10.1f %10.1f\n",
                file.filename().string().c_str(), seconds[0].size(), triangles, here, there,
                there / here, median(memory[0]), median(memory[1]));
    std::fflush(stdout);
  }
  return 0;
}
