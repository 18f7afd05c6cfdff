#pragma once
// The human-readable form of `blankflat info`.

#include <string>

#include "cad/describe.hpp"

namespace blankflat::app {

/// Several lines: the file, its bodies (with sheet thickness), its faces with their roles,
/// its edges (only the free ones when there are more than 200), and warnings.
std::string info_text(const CadInfo& info);

}  // namespace blankflat::app
