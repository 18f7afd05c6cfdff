#include "mesh/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <string>

#include "mesh/error.hpp"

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
        throw Error("cannot write '" + path.string() +
                    "': the folder does not exist or is not writable");
      }
      write(out);
      out.flush();
      if (!out) throw Error("writing '" + path.string() + "' failed: is the disk full?");
    }
    fs::rename(tmp, path);
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
}

}  // namespace blankflat
