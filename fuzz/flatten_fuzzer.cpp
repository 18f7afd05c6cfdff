// Fuzzes flatten() on small meshes: lifted grid sheets with holes and notches, raw triangle
// soups (non-manifold, disconnected, closed, degenerate) and sheets with one arbitrary
// coordinate (NaN, infinite, huge). flatten() must either throw blankflat::Error or return a
// finite flat pattern in which no real triangle is flipped or collapsed, counted here from the
// positions. Floating-point traps are on during the call, so a division by zero, an invalid
// operation or an overflow anywhere inside is a crash, not a NaN in a blank.

#include <fenv.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "core/error.hpp"
#include "core/geometry.hpp"
#include "flatten/flatten.hpp"
#include "testing/fuzz_input.hpp"

namespace {

using namespace blankflat;

// Traps FE_DIVBYZERO, FE_INVALID and FE_OVERFLOW while alive; libFuzzer's own code runs untrapped.
struct FloatingPointTraps {
  FloatingPointTraps() {
    feclearexcept(FE_ALL_EXCEPT);
    feenableexcept(FE_DIVBYZERO | FE_INVALID | FE_OVERFLOW);
  }
  ~FloatingPointTraps() {
    fedisableexcept(FE_ALL_EXCEPT);
    feclearexcept(FE_ALL_EXCEPT);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Bytes in(data, size);
  auto [options, mesh] = fuzz::flatten_case(in);

  FlatResult result;
  try {
    const FloatingPointTraps traps;
    result = flatten(mesh, options);
  } catch (const Error&) {
    return 0;
  }
  if (result.uv.rows() != mesh.V.rows() || !result.uv.allFinite()) std::abort();
  int positive = 0, negative = 0, collapsed = 0;
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    if (mesh.face_tags[t] == kFillerTag) continue;
    const Eigen::Vector2d a = result.uv.row(mesh.F(t, 0)), b = result.uv.row(mesh.F(t, 1)),
                          c = result.uv.row(mesh.F(t, 2));
    const double cross = orient2d(a, b, c);
    (cross > 0 ? positive : cross < 0 ? negative : collapsed) += 1;
  }
  if ((positive > 0 && negative > 0) || collapsed > 0 || result.distortion.flipped_triangles != 0) {
    std::abort();
  }
  return 0;
}
