#include "core/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <string>

#include "core/error.hpp"

namespace blankflat {

namespace fs = std::filesystem;

void write_file_atomically(const fs::path& path, const std::function<void(std::ostream&)>& write,
                           bool binary) {
  // A name unique per process and call, so parallel workers never share a temporary file.
  static std::atomic<unsigned> counter{0};
  fs::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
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
