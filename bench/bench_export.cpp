// Export figures: how long contour extraction (fitting, crossing checks) and the writers take,
// and how many DXF segments a long curved boundary becomes, as the boundary grows.
//
// The part is a flat elliptical ring (semi-axes 300 x 200 mm) with a round hole of radius 100 mm,
// meshed as a polar grid of `rings` x `m` quads; nothing is tagged, so the fitter works blind.

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>

#include "export/blanks.hpp"
#include "export/dxf.hpp"
#include "export/report.hpp"
#include "export/svg.hpp"

using namespace blankflat;

namespace {

TriMesh ring(int m, int rings) {
  TriMesh mesh;
  mesh.V.resize((rings + 1) * m, 3);
  for (int j = 0; j <= rings; ++j) {
    const double s = static_cast<double>(j) / rings;  // 0: hole, 1: outer ellipse
    for (int i = 0; i < m; ++i) {
      const double a = 2.0 * std::numbers::pi * i / m;
      const double rx = 100.0 + s * 200.0, ry = 100.0 + s * 100.0;
      mesh.V.row(j * m + i) << rx * std::cos(a), ry * std::sin(a), 0.0;
    }
  }
  mesh.F.resize(2 * rings * m, 3);
  int t = 0;
  for (int j = 0; j < rings; ++j) {
    for (int i = 0; i < m; ++i) {
      const int a = j * m + i, b = j * m + (i + 1) % m, c = a + m, d = b + m;
      mesh.F.row(t++) << a, d, b;  // counter-clockwise: c and d lie outward of a and b
      mesh.F.row(t++) << a, c, d;
    }
  }
  mesh.face_tags = Eigen::VectorXi::Zero(mesh.F.rows());
  return mesh;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main() {
  const auto dir = std::filesystem::temp_directory_path() / "blankflat-bench-export";
  std::filesystem::create_directories(dir);
  std::cout
      << "boundary_points triangles extract_s dxf_s svg_s outer_segments outer_arcs hole dxf_kB\n";
  for (const int m : {1000, 10000, 100000, 400000}) {
    const TriMesh mesh = ring(m, 4);
    const Eigen::Matrix<double, Eigen::Dynamic, 2> uv = mesh.V.leftCols<2>();
    auto t0 = std::chrono::steady_clock::now();
    const std::vector<Blank> blanks = extract_blanks(mesh, uv);
    const double extract = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    write_dxf(dir / "ring.dxf", blanks);
    const double dxf = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    write_svg(dir / "ring.svg", blanks);
    const double svg = seconds_since(t0);
    const BlankFigures fig = measure_blanks(blanks);
    std::cout << fmt::format(
        "{} {} {:.3f} {:.4f} {:.4f} {} {} {} {:.1f}\n", 2 * m, mesh.triangle_count(), extract, dxf,
        svg, blanks[0].outer.segment_count(), fig.arcs,
        blanks[0].holes[0].is_circle ? "circle" : "arcs",
        static_cast<double>(std::filesystem::file_size(dir / "ring.dxf")) / 1024.0);
  }
  std::filesystem::remove_all(dir);
  return 0;
}
