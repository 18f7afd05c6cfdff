// Fuzzes the DXF reader, then the cut loops, a quarter turn and the DXF writer on whatever it
// reads. Any input must either throw blankflat::Error or give a drawing whose entities lie on
// its layers with well-formed, finite curves; its cut loops must be closed and well formed, a
// quarter turn and its inverse must give the same points back, and the drawing written as DXF
// (R2000 and R12) must hold no non-finite number and read again without error.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "core/trimesh.hpp"
#include "export/cut_loops.hpp"
#include "export/dxf.hpp"
#include "export/dxf_read.hpp"

namespace {

using namespace blankflat;

bool well_formed(const Contour& c) {
  if (c.points.empty() || c.bulges.size() != c.points.size() - (c.closed ? 0 : 1)) return false;
  for (const Eigen::Vector2d& p : c.points) {
    if (!all_finite(p)) return false;
  }
  for (double b : c.bulges) {
    if (!is_finite(b)) return false;
  }
  return true;
}

void check(const Drawing& d) {
  for (const DrawingEntity& e : d.entities) {
    if (e.layer < 0 || e.layer >= static_cast<int>(d.layers.size())) std::abort();
    if (e.kind == DrawingEntity::Kind::text) {
      if (!all_finite(e.at) || !is_finite(e.height) || !is_finite(e.angle_deg)) std::abort();
    } else if (!well_formed(e.curve) || e.curve.points.size() < 2) {
      std::abort();
    }
  }
}

// Every real-valued group (codes 10 to 59) of a written DXF is a finite number.
void check_numbers(const std::string& dxf) {
  std::istringstream lines(dxf);
  std::string code, value;
  while (std::getline(lines, code) && std::getline(lines, value)) {
    const int c = std::stoi(code);
    if (c >= 10 && c < 60 &&
        (value.find("nan") != std::string::npos || value.find("inf") != std::string::npos)) {
      std::abort();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  Drawing drawing;
  try {
    drawing = read_dxf(in, "input.dxf").drawing;
  } catch (const Error&) {
    return 0;
  }
  check(drawing);
  for (const CutLoop& loop : cut_loops(drawing, 0.01)) {
    if (!loop.contour.closed || !well_formed(loop.contour) || loop.entities.empty()) std::abort();
  }
  const Drawing back =
      moved(moved(drawing, 90.0, Eigen::Vector2d::Zero()), -90.0, Eigen::Vector2d::Zero());
  for (size_t e = 0; e < drawing.entities.size(); ++e) {
    if (back.entities[e].curve.points != drawing.entities[e].curve.points) std::abort();
  }
  for (const DxfVersion version : {DxfVersion::r2000, DxfVersion::r12}) {
    std::ostringstream out;
    write_dxf(out, drawing, version);
    check_numbers(out.str());
    std::istringstream again(out.str());
    try {
      check(read_dxf(again, "written.dxf").drawing);
    } catch (const Error&) {
      std::abort();  // what blankflat writes, it reads
    }
  }
  return 0;
}
