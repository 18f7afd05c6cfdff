#include <dlfcn.h>

#include "sparse_module.hpp"

namespace blankflat::numerics {

const SparseModule* sparse_module() {
#ifdef BLANKFLAT_SPARSE_MODULE
  static const SparseModule* const module = []() -> const SparseModule* {
    // By its build path, as the IGES reader: the module is part of the build, not installed.
    void* handle = dlopen(BLANKFLAT_SPARSE_MODULE, RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) return nullptr;
    const auto entry =
        reinterpret_cast<const SparseModule* (*)()>(dlsym(handle, "blankflat_sparse_module"));
    if (entry == nullptr) return nullptr;
    apply_openmp_policy(handle);
    return entry();
  }();
  return module;
#else
  return nullptr;
#endif
}

}  // namespace blankflat::numerics
