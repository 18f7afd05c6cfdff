#pragma once
// Work split over two threads that gives the same result as on one.

#include <cfenv>
#include <system_error>
#include <thread>

namespace blankflat {

/// Runs `there` on a second thread while `here` runs on the caller's, and returns when both are
/// done; both in turn on the caller's thread when `two_threads` is false or no thread can be had
/// (under an address-space limit its stack may not fit). The second thread takes the caller's
/// floating-point environment, so traps the caller enabled hold there too. Neither may throw.
template <class Here, class There>
void run_beside(bool two_threads, const Here& here, const There& there) {
  std::thread other;
  if (two_threads) {
    std::fenv_t caller;
    std::fegetenv(&caller);
    try {
      other = std::thread([&there, caller] {
        std::fesetenv(&caller);
        there();
      });
    } catch (const std::system_error&) {
    }
  }
  here();
  if (other.joinable())
    other.join();
  else
    there();
}

}  // namespace blankflat
