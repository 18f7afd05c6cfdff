#include "numerics/openmp_regions.hpp"

#include <dlfcn.h>

#include <atomic>

#include "sparse_module.hpp"

namespace blankflat::numerics {

namespace {

std::atomic<bool> serial_asked{false};
std::atomic<void*> sparse_handle{nullptr};

// Looked up, not linked: the runtime to set is the one CHOLMOD loaded (GCC's, whichever compiler
// built blankflat), and a CHOLMOD without OpenMP loads none.
void make_serial(void* scope) {
  using SetLevels = void (*)(int);
  if (const auto set = reinterpret_cast<SetLevels>(dlsym(scope, "omp_set_max_active_levels")))
    set(0);  // no region may be active: each runs on the thread that opens it
}

}  // namespace

void run_openmp_regions_serially() {
  serial_asked = true;
  make_serial(RTLD_DEFAULT);
  if (void* handle = sparse_handle.load()) make_serial(handle);
}

void apply_openmp_policy(void* handle) {
  sparse_handle = handle;  // the sparse module's runtime, which RTLD_DEFAULT does not see
  if (serial_asked) make_serial(handle);
}

}  // namespace blankflat::numerics
