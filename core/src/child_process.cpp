#include "core/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <new>
#include <utility>

#include "core/error.hpp"

namespace blankflat {

namespace {

// The first byte the child writes says what follows.
constexpr char kResult = 'R';
constexpr char kOutOfMemory = 'M';

void write_all(int fd, const char* data, size_t size) {
  while (size > 0) {
    const ssize_t n = write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    data += n;
    size -= static_cast<size_t>(n);
  }
}

[[noreturn]] void run_child(const std::function<std::string()>& work, const ChildLimits& limits,
                            int fd, pid_t parent) {
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(1);  // the caller died before the line above took effect
  std::signal(SIGPIPE, SIG_DFL);
  become_worker(limits.keep_output, limits.max_memory_mb);
  std::string message;
  try {
    message = kResult + work();
  } catch (const std::bad_alloc&) {
    message.assign(1, kOutOfMemory);
  } catch (...) {
    _exit(1);
  }
  write_all(fd, message.data(), message.size());
  _exit(0);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

void become_worker(bool keep_output, double max_memory_mb) {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (!keep_output) {
    const int null = open("/dev/null", O_WRONLY);
    if (null >= 0) {
      dup2(null, STDOUT_FILENO);
      dup2(null, STDERR_FILENO);
    }
  }
  limit_address_space(max_memory_mb);
}

void limit_address_space(double megabytes) {
  if (megabytes <= 0 || !kAddressSpaceCanBeLimited) return;
  rlimit current{};
  getrlimit(RLIMIT_AS, &current);
  rlim_t bytes = static_cast<rlim_t>(megabytes * 1024.0 * 1024.0);
  if (current.rlim_max != RLIM_INFINITY) bytes = std::min(bytes, current.rlim_max);
  const rlimit limit{bytes, current.rlim_max};
  setrlimit(RLIMIT_AS, &limit);
}

bool came_near_memory_limit() {
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return false;
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmPeak:", 0) != 0) continue;
    const double peak_bytes = std::strtod(line.c_str() + 7, nullptr) * 1024.0;  // given in kB
    // One failed request may have been large: the headroom left must exceed what one stage of a
    // part asks at once (tens of MB).
    const double bytes = static_cast<double>(limit.rlim_cur);
    return peak_bytes + std::max(64.0 * 1024.0 * 1024.0, 0.25 * bytes) >= bytes;
  }
  return false;
}

std::string signal_text(int signal) {
  const char* name = strsignal(signal);
  return "signal " + std::to_string(signal) + " (" + (name ? name : "unknown") + ")";
}

ChildOutcome run_in_child(const std::function<std::string()>& work, const ChildLimits& limits) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {
    throw Error("cannot start a reader process: " + std::string(std::strerror(errno)),
                ErrorCode::crashed);
  }
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    throw Error("cannot start a reader process: " + std::string(std::strerror(errno)),
                ErrorCode::crashed);
  }
  if (pid == 0) {
    close(fds[0]);
    run_child(work, limits, fds[1], parent);
  }
  close(fds[1]);

  ChildOutcome outcome;
  const auto start = std::chrono::steady_clock::now();
  const auto past_deadline = [&] {
    return limits.timeout_seconds > 0 && seconds_since(start) > limits.timeout_seconds;
  };
  std::string received;
  bool timed_out = false;
  char buffer[65536];
  for (;;) {
    if (past_deadline()) {
      timed_out = true;
      break;
    }
    pollfd watch{fds[0], POLLIN, 0};
    if (poll(&watch, 1, 50) <= 0) continue;  // nothing yet, or a signal: check the clock again
    const ssize_t n = read(fds[0], buffer, sizeof buffer);
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (n <= 0) break;  // end of output: the child has exited or is exiting
    received.append(buffer, static_cast<size_t>(n));
  }
  close(fds[0]);

  int status = 0;
  for (;;) {
    if (timed_out) kill(pid, SIGKILL);
    const pid_t done = waitpid(pid, &status, timed_out ? 0 : WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) break;
    if (done == 0) {
      if (past_deadline()) {
        timed_out = true;
      } else {
        usleep(1000);
      }
    }
  }

  if (timed_out) {
    outcome.end = ChildOutcome::End::timed_out;
  } else if (WIFSIGNALED(status)) {
    outcome.end = ChildOutcome::End::crashed;
    outcome.signal = WTERMSIG(status);
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && !received.empty() &&
             received[0] == kResult) {
    outcome.end = ChildOutcome::End::finished;
    received.erase(0, 1);
    outcome.output = std::move(received);
  } else {
    outcome.end = ChildOutcome::End::failed;
    outcome.out_of_memory = !received.empty() && received[0] == kOutOfMemory;
    outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  return outcome;
}

}  // namespace blankflat
