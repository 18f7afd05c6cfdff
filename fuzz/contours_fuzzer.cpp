// Fuzzes contour building and the DXF and SVG writers on random flat sheets (fuzz_input.hpp).
// extract_blanks() must either throw blankflat::Error or return blanks that pass check_blank()
// and whose DXF and SVG hold no non-finite number. Unless some edge is tagged as a CAD curve other
// than a line, the blanks' areas (outer minus holes) must also match the area of the real
// triangles within the chordal tolerance along the contours. Edges on a CAD curve are fitted
// through their vertices only (those lie on the true curve, the chords do not), so a tag on a
// coarse run may bulge the contour away from the chords by much more than the tolerance.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "export/blanks.hpp"
#include "export/dxf.hpp"
#include "export/svg.hpp"
#include "testing/fuzz_input.hpp"

namespace {

using namespace blankflat;

void check_finite_text(const std::string& text) {
  if (text.find("nan") != std::string::npos || text.find("inf") != std::string::npos) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Bytes in(data, size);
  ContourOptions options;
  static const double tolerances[] = {0.01, 0.001, 0.1, 1.0};
  options.tolerance = tolerances[in.below(4)];
  options.fit_arcs = in.bit();
  options.fit_circles = in.bit();
  options.face_lines = in.bit();
  const TriMesh mesh = fuzz::grid_sheet(in, in.bit());
  const Eigen::Matrix<double, Eigen::Dynamic, 2> uv = mesh.V.leftCols(2);

  std::vector<Blank> blanks;
  try {
    blanks = extract_blanks(mesh, uv, options);
  } catch (const Error&) {
    return 0;
  }
  if (blanks.empty()) std::abort();
  double area = 0.0, perimeter = 0.0;
  for (const Blank& blank : blanks) {
    try {
      check_blank(blank, options.tolerance, "blank");
    } catch (const Error&) {
      std::abort();  // extract_blanks promises never to return a blank that fails the check
    }
    area += signed_area(blank.outer);
    perimeter += length(blank.outer);
    for (const Contour& hole : blank.holes) {
      area += signed_area(hole);
      perimeter += length(hole);
    }
  }
  const bool curve_tags =
      std::any_of(mesh.edge_tags.begin(), mesh.edge_tags.end(), [&](const EdgeTag& e) {
        return e.curve >= 0 && mesh.curves[e.curve].kind != CurveKind::line;
      });
  const double expected = fuzz::real_flat_area(mesh, uv);
  if (!curve_tags &&
      !(std::abs(area - expected) <= 2.0 * options.tolerance * perimeter + 1e-9 * expected)) {
    std::abort();
  }

  DxfOptions dxf;
  dxf.version = in.bit() ? DxfVersion::r12 : DxfVersion::r2000;
  dxf.notes = in.bit();
  dxf.part_name = "part";
  dxf.thickness = 1.5;
  dxf.content.face_lines = in.bit();
  dxf.content.center_marks = in.bit();
  std::ostringstream dxf_text, svg_text;
  write_dxf(dxf_text, blanks, dxf);
  write_svg(svg_text, blanks, {1.0, "part", dxf.content});
  check_finite_text(dxf_text.str());
  check_finite_text(svg_text.str());
  return 0;
}
