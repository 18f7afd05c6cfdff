#include "support.hpp"

#include <sys/wait.h>

#include <array>
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>

namespace blankflat::test {

namespace fs = std::filesystem;

namespace {

// A folder beside the checkout that CI must have and a fresh clone may lack.
std::optional<fs::path> shared_folder(const fs::path& dir, const char* what) {
  if (fs::is_directory(dir)) return dir;
  const char* ci = std::getenv("CI");
  if (ci != nullptr && std::string(ci) == "true") {
    FAIL("the " << what << " folder " << dir << " is missing; CI must have it beside the checkout");
  }
  WARN("skipped: the " << what << " folder " << dir << " is missing (it lives beside the checkout)");
  return std::nullopt;
}

}  // namespace

std::optional<fs::path> cad_data_dir() { return shared_folder(BLANKFLAT_CAD_DATA_DIR, "real parts"); }

std::optional<fs::path> crash_data_dir() { return shared_folder(BLANKFLAT_CRASH_DATA_DIR, "OpenCASCADE crashers"); }

fs::path samples_dir() { return fs::path(BLANKFLAT_SOURCE_DIR) / "samples"; }

fs::path scratch_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("blankflat-test-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string python() { return BLANKFLAT_PYTHON; }

nlohmann::json read_dxf(const fs::path& dxf) {
  std::string out;
  const int rc = run(python() + " " + quoted(samples_dir().parent_path() / "tests" / "dxf_roundtrip.py") + " " +
                         quoted(dxf) + " 2>/dev/null",
                     &out);
  INFO(out);
  REQUIRE(rc == 0);
  return nlohmann::json::parse(out);
}

fs::path blankflat_exe() {
  const char* exe = std::getenv("BLANKFLAT_EXE");
  REQUIRE(exe != nullptr);
  return exe;
}

int run(const std::string& command, std::string* output) {
  const std::string full = command + " 2>&1";
  FILE* pipe = popen(full.c_str(), "r");
  REQUIRE(pipe != nullptr);
  std::array<char, 4096> buffer{};
  std::string text;
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) text += buffer.data();
  const int status = pclose(pipe);
  if (output != nullptr) *output = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string quoted(const std::filesystem::path& path) {
  // Built by appending: GCC 12 warns of a false overlap (-Wrestrict) in "'" + string.
  std::string q = "'";
  q += path.string();
  q += '\'';
  return q;
}

}  // namespace blankflat::test
