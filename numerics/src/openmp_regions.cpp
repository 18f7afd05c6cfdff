#include "numerics/openmp_regions.hpp"

#include <dlfcn.h>

namespace blankflat::numerics {

void run_openmp_regions_serially() {
  // Looked up in the process, not linked: the runtime to set is the one CHOLMOD loaded (GCC's,
  // whichever compiler built blankflat), and a CHOLMOD without OpenMP loads none.
  using SetLevels = void (*)(int);
  if (const auto set =
          reinterpret_cast<SetLevels>(dlsym(RTLD_DEFAULT, "omp_set_max_active_levels")))
    set(0);  // no region may be active: each runs on the thread that opens it
}

}  // namespace blankflat::numerics
