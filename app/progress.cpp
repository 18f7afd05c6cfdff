#include "progress.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <cstdio>

namespace blankflat::app {

namespace {

std::string clock_text(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
                   : fmt::format("{:02}:{:02}", s / 60, s % 60);
}

}  // namespace

Progress::Progress(std::size_t total, bool quiet)
    : total_(total),
      quiet_(quiet),
      terminal_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

void Progress::part_done(const std::string& part, const std::string& status,
                         const std::string& error, double seconds) {
  ++done_;
  if (status == "failed") ++failed_;
  if (quiet_ && status != "failed") return;
  if (terminal_ && !quiet_) std::fputs("\r\033[K", stderr);
  if (status == "failed") {
    fmt::print(stderr, "FAILED  {}: {}\n", part, error);
  } else if (status == "ok") {
    fmt::print(stderr, "ok      {} ({:.1f} s)\n", part, seconds);
  } else if (!terminal_) {
    fmt::print(stderr, "skipped {} (up to date)\n", part);
  }
  draw();
}

void Progress::tick() {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ > std::chrono::milliseconds(250)) draw();
}

void Progress::draw() {
  last_draw_ = std::chrono::steady_clock::now();
  if (!terminal_ || quiet_) return;
  const double elapsed = std::chrono::duration<double>(last_draw_ - start_).count();
  constexpr int kWidth = 30;
  const int filled = total_ == 0 ? kWidth : static_cast<int>(kWidth * done_ / total_);
  std::string eta = "--:--";
  if (done_ > 0 && done_ < total_) eta = clock_text(elapsed / done_ * (total_ - done_));
  fmt::print(stderr, "\r\033[K[{}{}] {}/{} parts, {} failed, {} elapsed, {} left",
             std::string(filled, '#'), std::string(kWidth - filled, '.'), done_, total_, failed_,
             clock_text(elapsed), eta);
  std::fflush(stderr);
}

void Progress::finish() {
  if (terminal_ && !quiet_) std::fputs("\n", stderr);
}

}  // namespace blankflat::app
