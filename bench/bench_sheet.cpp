// Sheet preparation figures: how hole filling affects the flat pattern of a developable patch
// (CGAL faired patch vs a fan from the hole's centroid vs no filling, at two filler
// stiffnesses), and how long prepare_sheets takes on a large tube.
//
// Usage: bench_sheet

#include <chrono>
#include <cstdio>

#include "flatten/flatten.hpp"
#include "sheet/sheet.hpp"
#include "testing/sheet_meshes.hpp"

using namespace blankflat;
using namespace blankflat::test;

namespace {

// The naive filler: each hole closed by a fan from the centroid of its boundary vertices.
TriMesh fan_filled(const Sheet& s) {
  TriMesh m = s.mesh;
  const int nv = m.vertex_count();
  const int nf = m.triangle_count();
  int added_f = 0;
  for (const auto& h : s.holes) added_f += static_cast<int>(h.size());
  m.V.conservativeResize(nv + static_cast<int>(s.holes.size()), 3);
  m.F.conservativeResize(nf + added_f, 3);
  m.face_tags.conservativeResize(nf + added_f);
  int f = nf;
  for (size_t i = 0; i < s.holes.size(); ++i) {
    const auto& h = s.holes[i];
    const int c = nv + static_cast<int>(i);
    m.V.row(c).setZero();
    for (int v : h) m.V.row(c) += m.V.row(v) / static_cast<double>(h.size());
    for (size_t k = 0; k < h.size(); ++k) {
      m.F.row(f) << c, h[(k + 1) % h.size()], h[k];
      m.face_tags[f++] = kFillerTag;
    }
  }
  return m;
}

void measure(const char* patch, const char* method, const HolePatch& c, const Sheet& s,
             const TriMesh& m, double stiffness) {
  FlattenOptions o;
  o.filler_stiffness = stiffness;
  const FlatResult r = flatten(m, o);
  Flat truth = Flat::Zero(m.vertex_count(), 2);
  for (int v = 0; v < static_cast<int>(s.source_vertex.size()); ++v)
    if (s.source_vertex[v] >= 0) truth.row(v) = c.developed.row(s.source_vertex[v]);
  std::printf("%-14s %-13s %9.0e %11.5f %11.5f %12.5f %12.5f %11.5f\n", patch, method, stiffness,
              r.distortion.strain_rms_percent, r.distortion.strain_max_percent,
              widest(r.uv, s.holes[0]) - widest(truth, s.holes[0]),
              widest(r.uv, s.holes[1]) - widest(truth, s.holes[1]),
              rigid_fit_error(s.source_vertex, r.uv, c.developed));
}

}  // namespace

int main() {
  std::printf(
      "Hole filling on developable patches with a 10 mm hole and a 20 x 6 mm slot (edge 2.5 mm)\n");
  std::printf("%-14s %-13s %9s %11s %11s %12s %12s %11s\n", "patch", "filler", "stiffness",
              "rms eps %", "max eps %", "hole err mm", "slot err mm", "fit err mm");
  const struct {
    const char* name;
    HolePatch patch;
  } patches[] = {
      {"cylinder R50", hole_patch(0.0, 50.0 * 2.0 * kPi / 3.0, 60.0, on_cylinder(50.0))},
      {"cylinder R20", hole_patch(0.0, 20.0 * 2.0 * kPi * 0.8, 40.0, on_cylinder(20.0))},
      {"cone 30 deg", hole_patch(60.0, 100.0, 60.0, on_cone(30.0 * kPi / 180.0))},
  };
  SheetOptions keep;
  keep.holes = HoleHandling::keep;
  for (const auto& [name, c] : patches) {
    const Sheet faired = prepare_sheets(c.mesh).at(0);
    const Sheet open = prepare_sheets(c.mesh, keep).at(0);
    const TriMesh fan = fan_filled(open);
    for (double k : {1.0, 1e-3}) {
      measure(name, "CGAL faired", c, faired, faired.mesh, k);
      measure(name, "centroid fan", c, open, fan, k);
    }
    measure(name, "none (keep)", c, open, open.mesh, 1.0);
  }

  std::printf("\nprepare_sheets on a closed tube (straight seam)\n");
  for (int n : {128, 256, 512}) {
    const TriMesh tube = closed_tube(100.0, 400.0, n, n);
    const auto t0 = std::chrono::steady_clock::now();
    const auto sheets = prepare_sheets(tube);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("  %7d triangles: %.3f s, %zu sheet, %zu seam\n", tube.triangle_count(), s,
                sheets.size(), sheets.at(0).seams.size());
  }
}
