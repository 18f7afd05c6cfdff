#pragma once
// The human-readable form of `blankflat info`.

#include <string>

#include "cad/describe.hpp"

namespace blankflat::app {

/// Several lines: the file, its bodies (with sheet thickness), its faces, and warnings.
std::string info_text(const CadInfo& info);

}  // namespace blankflat::app
