// Fuzzes one mesh reader (the format is picked by BLANKFLAT_FUZZ_EXTENSION), then cleaning and
// the topology queries on whatever it accepts. Any input must either give a mesh whose
// triangles index its vertices and whose coordinates are finite, or throw blankflat::Error;
// anything else (another exception, a crash, a sanitizer report) is a bug.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <string_view>
#include <utility>

#include "core/error.hpp"
#include "mesh/clean.hpp"
#include "mesh/io.hpp"
#include "mesh/topology.hpp"

namespace {

// Checks the topology report against facts counted here directly: every edge used by exactly
// one triangle lies in exactly one boundary loop, and a disk has one component, one loop and
// Euler characteristic 1.
void check_topology(const blankflat::TriMesh& mesh) {
  std::map<std::pair<int, int>, int> uses;
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.F(t, k), b = mesh.F(t, (k + 1) % 3);
      if (a != b) ++uses[std::minmax(a, b)];
    }
  }
  const auto boundary_edges =
      std::count_if(uses.begin(), uses.end(), [](const auto& e) { return e.second == 1; });
  const blankflat::TopologyReport r = blankflat::analyze_topology(mesh);
  long long loop_edges = 0;
  for (size_t i = 0; i < r.boundary_loops.size(); ++i) {
    const bool open = std::find(r.open_boundary_chains.begin(), r.open_boundary_chains.end(),
                                static_cast<int>(i)) != r.open_boundary_chains.end();
    loop_edges += static_cast<long long>(r.boundary_loops[i].size()) - (open ? 1 : 0);
  }
  if (loop_edges != boundary_edges || r.edge_count != static_cast<int>(uses.size())) std::abort();
  if (r.disk.is_disk && (r.component_count != 1 || r.boundary_loops.size() != 1 ||
                         r.euler_characteristic != 1 || !r.non_manifold_edges.empty())) {
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace blankflat;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  TriMesh mesh;
  try {
    mesh = read_mesh_bytes(bytes, "input" BLANKFLAT_FUZZ_EXTENSION);
  } catch (const Error&) {
    return 0;
  }
  const bool indices_valid = mesh.triangle_count() > 0 && mesh.F.minCoeff() >= 0 &&
                             mesh.F.maxCoeff() < mesh.vertex_count();
  if (!indices_valid || !mesh.V.allFinite() || mesh.face_tags.size() != mesh.F.rows()) std::abort();

  check_topology(mesh);
  try {
    const CleanResult cleaned = clean_mesh(mesh);
    const TriMesh& m = cleaned.mesh;
    if (m.triangle_count() > 0 && (m.F.minCoeff() < 0 || m.F.maxCoeff() >= m.vertex_count())) {
      std::abort();
    }
    check_topology(m);
  } catch (const Error&) {
    // Coordinates too large for the weld grid.
  }
  return 0;
}
