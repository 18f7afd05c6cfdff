// bench_mesh: speed of mesh reading, writing, welding and topology on a large sheet.
//
//   bench_mesh [--triangles N] [--folder DIR]
//
// Builds a wavy grid sheet of about N triangles (default 1e6), writes and reads it in every
// format, welds the triangle soup a binary STL gives back, and runs the topology analysis.
// Prints one line per step: CPU seconds and, for files, size in MB.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <functional>
#include <string>

#include "mesh/clean.hpp"
#include "mesh/io.hpp"
#include "mesh/topology.hpp"

using namespace blankflat;
namespace fs = std::filesystem;

namespace {

TriMesh wavy_grid(int n) {
  TriMesh m;
  m.V.resize((n + 1) * (n + 1), 3);
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double x = 0.37 * i, y = 0.41 * j;
      m.V.row(j * (n + 1) + i) << x, y, 5.0 * std::sin(x / 17.0) * std::cos(y / 23.0);
    }
  }
  m.F.resize(2 * n * n, 3);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, t = 2 * (j * n + i);
      m.F.row(t) << a, a + 1, a + n + 2;
      m.F.row(t + 1) << a, a + n + 2, a + n + 1;
    }
  }
  m.face_tags = Eigen::VectorXi::Zero(m.F.rows());
  return m;
}

// CPU seconds of this process: on a shared machine wall time mostly measures the neighbours.
double seconds(const std::function<void()>& f) {
  const std::clock_t start = std::clock();
  f();
  return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
}

}  // namespace

int main(int argc, char** argv) {
  long triangles = 1000000;
  fs::path folder = fs::temp_directory_path() / "blankflat-bench-mesh";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--triangles") == 0) triangles = std::atol(argv[i + 1]);
    if (std::strcmp(argv[i], "--folder") == 0) folder = argv[i + 1];
  }
  fs::create_directories(folder);
  const int n = static_cast<int>(std::lround(std::sqrt(triangles / 2.0)));
  const TriMesh m = wavy_grid(n);
  std::printf("sheet: %d vertices, %d triangles\n", m.vertex_count(), m.triangle_count());

  struct Format {
    const char* file;
    WriteMeshOptions options;
  };
  const Format formats[] = {{"sheet.obj", {}}, {"sheet.off", {}},
                            {"sheet.ply", {}}, {"sheet_ascii.ply", {MeshFormat::ply_ascii, true}},
                            {"sheet.stl", {}}, {"sheet_ascii.stl", {MeshFormat::stl_ascii, true}}};
  TriMesh soup;
  for (const Format& f : formats) {
    const fs::path p = folder / f.file;
    const double w = seconds([&] { write_mesh(p, m, f.options); });
    TriMesh r;
    const double rd = seconds([&] { r = read_mesh(p); });
    std::printf("%-16s write %6.3f s  read %6.3f s  %7.1f MB  (%d triangles read)\n", f.file, w, rd,
                static_cast<double>(fs::file_size(p)) / 1e6, r.triangle_count());
    if (std::strcmp(f.file, "sheet.stl") == 0) soup = std::move(r);
    fs::remove(p);
  }
  CleanResult welded;
  const double weld = seconds([&] { welded = clean_mesh(soup); });
  std::printf("clean_mesh on the STL soup: %6.3f s  (%d -> %d vertices, %d triangles removed)\n",
              weld, soup.vertex_count(), welded.mesh.vertex_count(),
              welded.report.removed_triangles());
  TopologyReport report;
  const double topo = seconds([&] { report = analyze_topology(welded.mesh); });
  std::printf("analyze_topology: %6.3f s  (disk: %s, %zu loops, Euler %d)\n", topo,
              report.disk.is_disk ? "yes" : "no", report.boundary_loops.size(),
              report.euler_characteristic);
  const double loops = seconds([&] { boundary_loops(welded.mesh); });
  std::printf("boundary_loops alone: %6.3f s\n", loops);
  fs::remove(folder);
  return 0;
}
