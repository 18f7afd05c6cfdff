#pragma once
// load_parts() and describe() with OpenCASCADE in a child process. OpenCASCADE 7.6's STEP and
// IGES readers dereference null pointers and recurse without bound on some damaged files, and
// no check of the text before reading finds every such file. In a child, a crash, a hang or a
// runaway allocation of the reader becomes a blankflat::Error and the caller goes on.
// load_parts() and describe() themselves run in the caller's process and take that risk.

#include <filesystem>

#include "cad/describe.hpp"
#include "cad/load_parts.hpp"

namespace blankflat {

/// Limits of the reading process; the defaults are the documented behaviour.
struct IsolationOptions {
  /// Seconds the reading and tessellation may take before the reader is stopped; 0: no
  /// limit. Large curved B-spline panels take tens of seconds at the default deflection.
  double timeout_seconds = 600.0;
  /// Address space of the reader in MB; 0: the caller's own limit.
  double max_memory_mb = 0.0;
};

/// load_parts() in a child process: the same result, or the same Error. Also throws Error
/// naming the file when the reader crashes ("OpenCASCADE crashed with signal 11 (Segmentation
/// fault) while reading this IGES file ..."), runs past options.timeout_seconds or out of memory.
/// The file's format and the checks of its text run first in the caller's process, so a missing,
/// empty or damaged file is refused without a child. Forks: call it before the program starts
/// threads of its own that may hold locks (the child has only the calling thread).
CadParts load_parts_isolated(const std::filesystem::path& path, const CadOptions& options = {},
                             const IsolationOptions& isolation = {});

/// describe() in a child process, with the errors of load_parts_isolated().
CadInfo describe_isolated(const std::filesystem::path& path, bool verbose = false,
                          const IsolationOptions& isolation = {});

}  // namespace blankflat
