#pragma once
// Running a piece of work in a forked child process, so that a crash, a hang or a runaway
// allocation inside it (in a third-party reader, say) cannot take the caller down.

#include <functional>
#include <string>

namespace blankflat {

/// Limits of run_in_child(); the defaults are the documented behaviour.
struct ChildLimits {
  /// Seconds the child may run before it is killed; 0 or less: no limit.
  double timeout_seconds = 0.0;
  /// Address space of the child in MB; 0 or less: the one the caller has. Never above the
  /// caller's own hard limit, and not applied under AddressSanitizer (see limit_address_space).
  double max_memory_mb = 0.0;
  /// Keep the child's stdout and stderr; otherwise they go to /dev/null, so a reader's chatter
  /// or a crash report cannot mix into the caller's one-line messages.
  bool keep_output = false;
};

/// How a child ended.
struct ChildOutcome {
  enum class End {
    finished,   ///< the work returned; `output` holds what it returned
    failed,     ///< the work threw std::bad_alloc (`out_of_memory`) or the child exited without a
                ///< result
    crashed,    ///< killed by a signal (`signal`)
    timed_out,  ///< killed after ChildLimits::timeout_seconds
  };
  End end = End::finished;
  std::string output;
  bool out_of_memory = false;  ///< failed: the work ran out of memory
  int signal = 0;              ///< crashed: the signal number
  int exit_code = 0;           ///< failed without a result: the child's exit status
};

/// Calls `work` in a child made with fork() and returns what it returned, or how the child
/// ended instead. The child dies with the caller (PR_SET_PDEATHSIG), never runs the caller's
/// exit handlers, and ends with _exit. An exception from `work` other than std::bad_alloc
/// ends the child without a result: catch it in `work` and encode it in the returned text.
/// fork() copies only the calling thread: call this before the program starts threads that
/// may hold locks the work needs. Throws Error when no process or pipe can be made.
ChildOutcome run_in_child(const std::function<std::string()>& work, const ChildLimits& limits = {});

/// What a forked worker process does first: Ctrl-C and SIGTERM end it at once (not the
/// caller's handlers), its stdout and stderr go to /dev/null unless `keep_output`, and its
/// address space is limited to `max_memory_mb` (see limit_address_space).
void become_worker(bool keep_output, double max_memory_mb);

/// False under AddressSanitizer (GCC's and clang's), which reserves terabytes of address space
/// for its shadow memory, so that any limit would fail every allocation.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSpaceCanBeLimited = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kAddressSpaceCanBeLimited = false;
#else
inline constexpr bool kAddressSpaceCanBeLimited = true;
#endif
#else
inline constexpr bool kAddressSpaceCanBeLimited = true;
#endif

/// Limits the calling process's address space to `megabytes` (never above its hard limit).
/// Does nothing for megabytes <= 0, and under AddressSanitizer, which reserves terabytes of
/// address space for its shadow memory so that any limit would fail every allocation.
void limit_address_space(double megabytes);

/// True when the calling process has an address-space limit and its peak virtual size
/// (/proc/self/status VmPeak) came within 64 MB or a quarter of it, whichever is more. A verdict on
/// a part reached there may only say that an allocation failed inside a library that reports such
/// failures its own way (OpenCASCADE's algorithms catch their out-of-memory exceptions and just end
/// not done).
bool came_near_memory_limit();

/// "signal 11 (Segmentation fault)": a signal's number and name for messages.
std::string signal_text(int signal);

}  // namespace blankflat
