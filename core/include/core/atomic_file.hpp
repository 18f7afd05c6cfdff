#pragma once
// Writing output files so that no half-written file ever exists under the final name.

#include <filesystem>
#include <functional>
#include <iosfwd>

namespace blankflat {

/// Calls `write` with a stream on a temporary file beside `path`, flushes it, and renames it
/// to `path` only when `write` returned and the stream is good. On any failure the temporary
/// file is removed and the previous content of `path` (if any) is left as it was.
/// Throws Error when the folder cannot be written; rethrows what `write` throws.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write, bool binary = false);

/// The temporary file write_file_atomically is writing in this process now, or nullptr: for
/// a signal handler that ends the process and must leave nothing partial (reading it is
/// async-signal-safe). One writer at a time; parallel writers are separate processes.
const char* temporary_in_progress();

}  // namespace blankflat
