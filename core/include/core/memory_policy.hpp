#pragma once
// The allocator policy of blankflat's programs (the command line and the flattening benchmark).
// Process-wide, so it belongs in a program's main, not in the library.

#include <malloc.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace blankflat {

/// Keeps freed heap memory for reuse instead of handing it back to the kernel at once. The
/// flattening frees and reallocates buffers of up to tens of megabytes; giving each back and
/// faulting it in again took about a quarter of the time of a small sheet on the development
/// machine, a virtual machine where every return of memory flushes the other core's TLB.
inline void keep_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 64 << 20);   // blocks below 64 MB come from the heap,
  mallopt(M_TRIM_THRESHOLD, 512 << 20);  // which shrinks only past 512 MB unused at its top
  mallopt(M_TOP_PAD, 16 << 20);          // and grows 16 MB at a time
}

/// Restarts the program once with glibc's `glibc.malloc.hugetlb=1` tunable, so that malloc
/// asks for transparent huge pages on the memory it takes from the kernel. A large sheet's
/// factors run to hundreds of megabytes; in 4 KB pages, faulting them in took a third of the
/// flattening time of a 250 000-triangle panel. glibc reads tunables only at start-up, hence
/// the restart. Does nothing unless the kernel gives huge pages on request ("[madvise]" in
/// /sys/kernel/mm/transparent_hugepage/enabled; under "always" they come anyway, under "never"
/// not at all), nor where the tunable is already set; if the restart fails, the program goes on
/// as it is.
inline void use_transparent_huge_pages(char** argv) {
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const std::string current = tunables ? tunables : "";
  if (current.find("glibc.malloc.hugetlb") != std::string::npos) return;
  std::string mode;
  std::getline(std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled"), mode);
  if (mode.find("[madvise]") == std::string::npos) return;
  std::string wanted = current;  // built by appends: GCC 12 warns falsely on a + b + c here
  if (!wanted.empty()) wanted += ':';
  wanted += "glibc.malloc.hugetlb=1";
  if (setenv("GLIBC_TUNABLES", wanted.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
}

/// True for a file of at least 4 MB: a mesh of some 100 000 triangles and up, or a large CAD
/// model. The restart loads the program a second time, some 50 ms, which is half the time a
/// sheet-metal part takes from STEP to DXF; huge pages pay only where the sheet's factors run
/// to tens of megabytes. Only the command's inputs are to be asked about: an output folder, or a
/// word that happens to name a folder of the working directory, says nothing of the sheet.
inline bool is_large_file(const std::filesystem::path& path) {
  constexpr std::uintmax_t kLarge = 4u << 20;
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  return !ec && size >= kLarge;
}

}  // namespace blankflat
