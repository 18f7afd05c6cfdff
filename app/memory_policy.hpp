#pragma once
// The allocator policy of blankflat's programs (the command line and the flattening benchmark).

#include <malloc.h>

namespace blankflat {

/// Keeps freed heap memory for reuse instead of handing it back to the kernel at once. The
/// flattening frees and reallocates buffers of up to tens of megabytes; giving each back and
/// faulting it in again took about a quarter of the time of a small sheet on the development
/// machine, a virtual machine where every return of memory flushes the other core's TLB.
/// Process-wide, so it belongs in a program's main, not in the library.
inline void keep_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 64 << 20);   // blocks below 64 MB come from the heap,
  mallopt(M_TRIM_THRESHOLD, 512 << 20);  // which shrinks only past 512 MB unused at its top
  mallopt(M_TOP_PAD, 16 << 20);          // and grows 16 MB at a time
}

}  // namespace blankflat
