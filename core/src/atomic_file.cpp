#include "core/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <fstream>
#include <string>

#include "core/error.hpp"

namespace blankflat {

namespace fs = std::filesystem;

namespace {

// Written before the file is made and cleared after it is renamed or removed, so a signal
// handler sees either nothing or a complete name.
char g_in_progress[4096];
volatile std::sig_atomic_t g_writing = 0;

}  // namespace

const char* temporary_in_progress() { return g_writing ? g_in_progress : nullptr; }

void write_file_atomically(const fs::path& path, const std::function<void(std::ostream&)>& write,
                           bool binary) {
  // A name unique per process and call, so parallel workers never share a temporary file.
  static std::atomic<unsigned> counter{0};
  fs::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  const std::string name = tmp.string();
  if (name.size() < sizeof(g_in_progress)) {
    name.copy(g_in_progress, name.size());
    g_in_progress[name.size()] = '\0';
    g_writing = 1;
  }
  struct Done {
    ~Done() { g_writing = 0; }
  } done;
  try {
    {
      std::ofstream out(tmp, binary ? std::ios::out | std::ios::binary : std::ios::out);
      if (!out) {
        throw Error(
            "cannot write '" + path.string() + "': the folder does not exist or is not writable",
            ErrorCode::write_failed);
      }
      write(out);
      // close() flushes the last buffer; a full disk may only show up here.
      out.close();
      if (out.fail())
        throw Error("writing '" + path.string() + "' failed: is the disk full?",
                    ErrorCode::write_failed);
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) {
      throw Error("cannot replace '" + path.string() + "': " + ec.message() +
                      " (is it a folder, or read-only?)",
                  ErrorCode::write_failed);
    }
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
}

}  // namespace blankflat
