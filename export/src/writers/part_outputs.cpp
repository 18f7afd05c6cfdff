#include "export/part_outputs.hpp"

#include <algorithm>
#include <stdexcept>

namespace blankflat {

const PartOutput& part_output(std::string PartFiles::*file) {
  const auto row = std::find_if(kPartOutputs.begin(), kPartOutputs.end(),
                                [&](const PartOutput& output) { return output.file == file; });
  if (row == kPartOutputs.end()) throw std::logic_error("a PartFiles member without its row");
  return *row;
}

}  // namespace blankflat
