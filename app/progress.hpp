#pragma once
// Batch progress on stderr: a redrawn bar on a terminal, one line per part otherwise.

#include <chrono>
#include <cstddef>
#include <string>

namespace blankflat::app {

class Progress {
 public:
  Progress(std::size_t total, bool quiet);
  /// Records one finished part (status ok, skipped or failed) and shows it.
  void part_done(const std::string& part, const std::string& status, const std::string& error,
                 double seconds);
  /// Redraws the bar (elapsed time moves on); cheap, call it often.
  void tick();
  /// Ends the bar's line.
  void finish();

 private:
  void draw();

  std::size_t total_;
  std::size_t done_ = 0;
  std::size_t failed_ = 0;
  bool quiet_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace blankflat::app
