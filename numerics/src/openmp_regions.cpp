#include "numerics/openmp_regions.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace blankflat::numerics {

void run_openmp_regions_serially() {
#ifdef _OPENMP
  omp_set_max_active_levels(0);  // no region may be active: each runs on one thread
#endif
}

}  // namespace blankflat::numerics
