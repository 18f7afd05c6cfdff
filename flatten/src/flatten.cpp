// The flattening's driver: the stages in order, and the restart and filler rest passes.

#include "flatten/flatten.hpp"

#include <algorithm>
#include <cfenv>
#include <chrono>
#include <cmath>
#include <future>
#include <memory>
#include <string>
#include <system_error>

#include "core/error.hpp"
#include "element_mesh.hpp"
#include "elements.hpp"
#include "forming/hill_swift.hpp"
#include "layouts.hpp"
#include "numerics/spd_solver.hpp"
#include "onestep.hpp"
#include "patterns.hpp"
#include "release.hpp"
#include "triangle_geometry.hpp"

namespace blankflat {

namespace {

using flatten_detail::check_options;
using flatten_detail::Complex;
using flatten_detail::convex_layout;
using flatten_detail::ElementMesh;
using flatten_detail::Elements;
using flatten_detail::factorize_metric;
using flatten_detail::far_pair;
using flatten_detail::flipped;
using flatten_detail::initial_graph;
using flatten_detail::Layout;
using flatten_detail::lbfgs_release;
using flatten_detail::make_elements;
using flatten_detail::Material;
using flatten_detail::newton_release;
using flatten_detail::onestep_release;
using flatten_detail::prepare;
using flatten_detail::Release;
using flatten_detail::ReleaseSettings;
using flatten_detail::scale_to_area;
using flatten_detail::VertexPattern;
using numerics::Solves;
using numerics::SpdSolver;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

FlatResult flatten(const TriMesh& mesh, const FlattenOptions& options) {
  check_options(options);
  const auto t0 = std::chrono::steady_clock::now();
  ElementMesh s = prepare(mesh, options);
  const bool paper = options.method == FlattenMethod::paper;
  const double nu = options.poisson, h = options.thickness, E = options.youngs_modulus;
  const double d = E * h / (1.0 - nu * nu);
  const Material mat{d, nu * d, 0.5 * (1.0 - nu) * d};
  Elements el = make_elements(s, options.parallel);
  ReleaseSettings set;
  set.anchors = far_pair(s);

  // The metric does not depend on the initial graph: factorize both at once, except on small
  // sheets, where starting a thread costs about what it saves (measured: 10 % faster at 6 000
  // and 15 000 vertices). The second thread takes the caller's floating-point environment, so
  // traps the caller enabled hold there too. The metric's factor is simplicial, so no BLAS:
  // Debian's serial OpenBLAS is not safe from two threads at once (a supernodal metric beside
  // the supernodal initial graph was measured to fail the latter as not positive definite).
  std::future<std::unique_ptr<SpdSolver<double>>> metric;
  if (!paper) {
    constexpr int kParallelVertices = 5000;
    const bool parallel = options.parallel && s.n() >= kParallelVertices;
    std::fenv_t caller;
    std::fegetenv(&caller);
    const auto factorize = [&, caller] {
      std::fesetenv(&caller);
      return factorize_metric(s, el, mat, set.anchors.first, options.use_cholmod);
    };
    try {
      metric = std::async(parallel ? std::launch::async : std::launch::deferred, factorize);
    } catch (const std::system_error&) {
      // No thread to be had (under an address-space limit, its stack may not fit): in turn.
      metric = std::async(std::launch::deferred, factorize);
    }
  }
  Layout X;
  {
    VertexPattern<Complex> pattern(s);
    SpdSolver<Complex> solver(options.use_cholmod, Solves::one);
    X = initial_graph(s, pattern, solver, options.constraint);
  }
  FlatResult result;
  result.initial_seconds = seconds_since(t0);

  const auto t1 = std::chrono::steady_clock::now();
  // The paper's precisions (section III.2) are absolute: 1e-2 for the displacement and 1e-3
  // for the force criterion; it gives no value for omega (0 < omega < 1). The standard mode
  // asks for equilibrium relative to the sheet: RMS force below 1e-7 of E h times the mean edge
  // (the force a strain of 1e-7 makes; on a 1.2 m floor panel the blank is then within 0.1 um
  // of its exact equilibrium, and a sliver-edged part whose contour still crossed itself at
  // 1e-6 comes out clean), RMS step below 1e-9 of the mean edge.
  const double rms = 1.0 / std::sqrt(static_cast<double>(s.n()));  // eq. 17/18 norm = RMS / sqrt(n)
  set.relaxation = options.relaxation > 0 ? options.relaxation : paper ? 0.7 : 1.0;
  set.displacement_tolerance = options.displacement_tolerance >= 0 ? options.displacement_tolerance
                               : paper                             ? 1e-2
                                                                   : 1e-9 * s.mean_edge * rms;
  set.force_tolerance = options.force_tolerance >= 0 ? options.force_tolerance
                        : paper                      ? 1e-3
                                                     : 1e-7 * E * h * s.mean_edge * rms;
  set.max_iterations = options.max_iterations;
  set.progress = &options.progress;
  std::unique_ptr<SpdSolver<double>> metric_solver = paper ? nullptr : metric.get();

  auto release = [&](Layout& Y) -> Release {
    if (paper) return newton_release(s, el, options.use_cholmod, mat, set, Y, result);
    if (!metric_solver) return {};
    return lbfgs_release(s, el, *metric_solver, mat, set, Y, result);
  };
  // Orientation: the intrinsic equations lay counter-clockwise triangles out counter-clockwise,
  // so flips can only come from a strongly curved sheet. The release may undo them; if it does
  // not, it starts again from a layout that has none and keeps it so.
  Release r = release(X);
  if (flipped(s, X) > 0) {
    X = convex_layout(mesh, s, options.use_cholmod);
    result.history.clear();
    r = release(X);
  }
  // Filler rests in the shape of a patch faired over the hole in 3D, which need not be the
  // shape the sheet around it develops to (a hole across a bend developed on its neutral
  // radius), so it pulls on the hole's edge a little. Released once, it takes the flat shape
  // it reached as its rest shape and the release runs again: it then holds the hole without
  // pulling, and the sheet settles at its own equilibrium.
  if (std::find(s.real.begin(), s.real.end(), 0) != s.real.end() && flipped(s, X) == 0) {
    for (int t = 0; t < s.m(); ++t) {
      if (s.real[t]) continue;
      const auto corner = [&](int k) {
        return Eigen::Vector3d(X(s.F[t][k], 0), X(s.F[t][k], 1), 0.0);
      };
      const LocalTriangle flat = local_triangle(corner(0), corner(1), corner(2));
      if (!flat.too_thin()) s.ref[t] = flat;
    }
    el = make_elements(s, options.parallel);
    if (!paper)
      metric_solver = factorize_metric(s, el, mat, set.anchors.first, options.use_cholmod);
    const int before = r.iterations;
    r = release(X);
    r.iterations += before;
  }
  if (options.method == FlattenMethod::onestep && flipped(s, X) == 0) {
    // The forces of the plastic membrane scale with the flow stress, not with E.
    const double flow = HillSwift(options.material).initial_flow_stress();
    set.force_tolerance = options.force_tolerance >= 0 ? options.force_tolerance
                                                       : 1e-7 * flow * h * s.mean_edge * rms;
    // A drawn part's blank holds about the part's area (more where the wall thickened), while
    // the paper's blank of it has lost some: start from that blank at the part's area.
    scale_to_area(s, X);
    const int before = r.iterations;
    r = onestep_release(s, el, options, set, X, result);
    r.iterations += before;
  }
  result.converged = r.converged && flipped(s, X) == 0;
  result.iterations = r.iterations;
  result.fem_seconds = seconds_since(t1);

  result.uv = Layout::Zero(mesh.vertex_count(), 2);
  for (int i = 0; i < s.n(); ++i) result.uv.row(s.original[i]) = X.row(i);
  result.distortion = measure_distortion(mesh, result.uv);
  // Seen on sheets that only look like disks: a hole or notch touching the boundary at one
  // vertex, where Tutte's circle visits that vertex twice.
  if (result.distortion.flipped_triangles > 0)
    throw Error("flatten: every flat layout tried folds " +
                    std::to_string(result.distortion.flipped_triangles) +
                    " triangles over, so the sheet is not a plain disk (a hole or notch may touch "
                    "its edge at one "
                    "vertex); cut it into simpler pieces",
                ErrorCode::folded);
  return result;
}

}  // namespace blankflat
