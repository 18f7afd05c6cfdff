// Fuzzes the STEP/IGES entry of cad/ as the command line uses it: describe_isolated() and
// load_parts_isolated() on the bytes written to a temporary file (OpenCASCADE reads files
// only), then sheet preparation on the mesh that comes back. Any input must either give a
// description and a mesh whose triangles index its vertices, or throw blankflat::Error.
// OpenCASCADE's translation runs in a child process, whose coverage the fuzzer does not see
// and whose crashes are refusals: what this target explores in-process is blankflat's own
// code, the checks of the text before reading and everything after a successful read. Inputs
// above 64 KB are skipped: OpenCASCADE's time grows fast with size, and small files reach the
// same code. The sheet is meshed coarsely and without the refinement to FEM element size:
// that refinement took nine tenths of each input's time (some 8,000 triangles on a sample
// part), and the tests of the samples and real parts cover it.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "cad/isolated_read.hpp"
#include "core/error.hpp"
#include "sheet/sheet.hpp"

namespace {

const std::filesystem::path& input_path() {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("blankflat-fuzz-" + std::to_string(getpid()) + BLANKFLAT_FUZZ_EXTENSION);
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return 0;
  const std::filesystem::path& path = input_path();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) std::abort();
  }
  // Twice this stays below the -timeout scripts/fuzz gives: a hanging reader is a refusal.
  blankflat::IsolationOptions isolation;
  isolation.timeout_seconds = 10.0;
  try {
    blankflat::describe_isolated(path, false, isolation);
    blankflat::CadOptions options;
    options.chordal_deflection = 0.05;
    options.relative_deflection = 1e-3;
    options.angular_deflection = 0.5;
    options.max_edge_length = -1.0;
    for (const blankflat::CadPart& part :
         blankflat::load_parts_isolated(path, options, isolation).parts) {
      const blankflat::TriMesh& m = part.sheet.mesh;
      if (m.triangle_count() > 0 && (m.F.minCoeff() < 0 || m.F.maxCoeff() >= m.vertex_count()))
        std::abort();
      if (!blankflat::all_finite(m.V)) std::abort();
      for (const blankflat::Sheet& prepared : blankflat::prepare_sheets(m)) {
        const blankflat::TriMesh& p = prepared.mesh;
        if (p.triangle_count() > 0 && (p.F.minCoeff() < 0 || p.F.maxCoeff() >= p.vertex_count()))
          std::abort();
      }
    }
  } catch (const blankflat::Error&) {
  }
  std::filesystem::remove(path);
  return 0;
}
