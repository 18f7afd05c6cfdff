#pragma once
// The OpenMP policy of blankflat's programs. Process-wide, so it belongs in a program's main.

namespace blankflat::numerics {

/// Runs every OpenMP parallel region of the process on the thread that opens it. Debian's
/// CHOLMOD (SuiteSparse 5.12) opens a region of four threads for each large supernode it clears
/// or assembles, on any machine; on two cores, with the flattening's second thread busy beside
/// it, those threads mostly wait for each other. Measured with bench_flatten: the 250 000-
/// triangle floor 0.83 s instead of 0.95 to 1.17 s, the 1M-triangle fender 4.6 s instead of 5.0
/// to 5.4 s. The results do not change: those regions copy and clear, each index by itself.
/// Does nothing where no OpenMP runtime is loaded (a CHOLMOD built without it, or none).
void run_openmp_regions_serially();

}  // namespace blankflat::numerics
