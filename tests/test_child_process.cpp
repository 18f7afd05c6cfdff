// run_in_child: what a child returns comes back whole, and every way a child can end instead
// (a crash, a hang, an exception, running out of memory) is told apart.

#include <unistd.h>

#include <catch2/catch.hpp>
#include <csignal>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/child_process.hpp"

using blankflat::ChildLimits;
using blankflat::ChildOutcome;
using blankflat::run_in_child;

TEST_CASE("child process: a result of megabytes comes back byte for byte", "[child]") {
  std::string expected(5'000'000, '\0');
  for (size_t i = 0; i < expected.size(); ++i) expected[i] = static_cast<char>((i * 7919) % 251);
  const ChildOutcome outcome = run_in_child([&] { return expected; });
  REQUIRE(outcome.end == ChildOutcome::End::finished);
  CHECK(outcome.output == expected);
}

TEST_CASE("child process: the child runs in another process", "[child]") {
  const pid_t parent = getpid();
  const ChildOutcome outcome = run_in_child([] { return std::to_string(getpid()); });
  REQUIRE(outcome.end == ChildOutcome::End::finished);
  CHECK(std::stol(outcome.output) != parent);
}

TEST_CASE("child process: a crash is reported with its signal", "[child]") {
  const ChildOutcome outcome = run_in_child([]() -> std::string { std::abort(); });
  CHECK(outcome.end == ChildOutcome::End::crashed);
  CHECK(outcome.signal == SIGABRT);
  CHECK(blankflat::signal_text(SIGSEGV).find("signal 11") == 0);
}

TEST_CASE("child process: a hang is stopped at the timeout", "[child]") {
  ChildLimits limits;
  limits.timeout_seconds = 0.3;
  const auto start = std::chrono::steady_clock::now();
  const ChildOutcome outcome = run_in_child(
      []() -> std::string {
        for (;;) pause();
      },
      limits);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CHECK(outcome.end == ChildOutcome::End::timed_out);
  CHECK(seconds >= 0.3);
  CHECK(seconds < 10.0);
}

TEST_CASE("child process: an exception other than bad_alloc ends the child without a result",
          "[child]") {
  const ChildOutcome outcome =
      run_in_child([]() -> std::string { throw std::runtime_error("lost"); });
  CHECK(outcome.end == ChildOutcome::End::failed);
  CHECK_FALSE(outcome.out_of_memory);
  CHECK(outcome.output.empty());
}

TEST_CASE("child process: running out of memory is told apart", "[child]") {
  const ChildOutcome thrown = run_in_child([]() -> std::string { throw std::bad_alloc(); });
  CHECK(thrown.end == ChildOutcome::End::failed);
  CHECK(thrown.out_of_memory);

  if (!blankflat::kAddressSpaceCanBeLimited) return;
  // The address-space limit itself: 256 MB cannot hold a 2 GB vector.
  ChildLimits limits;
  limits.max_memory_mb = 256;
  const ChildOutcome limited = run_in_child(
      [] {
        std::vector<char> big(size_t{2} << 30, 1);
        return std::string(1, big.back());
      },
      limits);
  CHECK(limited.end == ChildOutcome::End::failed);
  CHECK(limited.out_of_memory);
}
