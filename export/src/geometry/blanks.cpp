#include "export/blanks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <unordered_map>

#include "core/error.hpp"
#include "core/geometry.hpp"
#include "core/trimesh.hpp"
#include "export/fit.hpp"
#include "flat_pattern_check.hpp"
#include "mesh/topology.hpp"

namespace blankflat {

using Eigen::Vector2d;
using UV = VertexUV;

namespace {

std::uint64_t directed_key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}
std::uint64_t undirected_key(int a, int b) { return directed_key(std::min(a, b), std::max(a, b)); }

TriMesh real_triangles(const TriMesh& mesh) {
  const bool tagged = mesh.face_tags.size() == mesh.F.rows();
  TriMesh real;
  real.V = mesh.V;
  real.curves = mesh.curves;
  real.edge_tags = mesh.edge_tags;
  std::vector<int> keep;
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    if (!is_filler(mesh, t)) keep.push_back(t);
  }
  real.F.resize(static_cast<Eigen::Index>(keep.size()), 3);
  real.face_tags.resize(static_cast<Eigen::Index>(keep.size()));
  for (size_t i = 0; i < keep.size(); ++i) {
    real.F.row(static_cast<Eigen::Index>(i)) = mesh.F.row(keep[i]);
    real.face_tags(static_cast<Eigen::Index>(i)) = tagged ? mesh.face_tags(keep[i]) : kNoFaceTag;
  }
  return real;
}

double triangle_area(const UV& uv, const Eigen::Vector3i& f) {
  const Vector2d a = uv.row(f(0)).transpose();
  return 0.5 * cross2(uv.row(f(1)).transpose() - a, uv.row(f(2)).transpose() - a);
}

double polygon_area(const std::vector<Vector2d>& p) {
  double twice = 0.0;
  for (size_t i = 0; i < p.size(); ++i) twice += cross2(p[i], p[(i + 1) % p.size()]);
  return 0.5 * twice;
}

// Turns one boundary loop into lines, arcs or a circle.
class LoopSimplifier {
 public:
  LoopSimplifier(const TriMesh& mesh, const ContourOptions& options)
      : mesh_(mesh), options_(options) {
    for (const EdgeTag& e : mesh.edge_tags) {
      if (e.curve >= 0 && e.curve < static_cast<int>(mesh.curves.size())) {
        curve_of_edge_[undirected_key(e.a, e.b)] = e.curve;
      }
    }
  }

  // `points` with `tags[i]` the CAD curve of the edge points[i] -> points[i + 1] (or -1);
  // closed loops repeat nothing and their last edge runs back to the start.
  Contour simplify_closed(const std::vector<Vector2d>& points, const std::vector<int>& tags,
                          bool ccw, std::vector<std::string>& warnings) const {
    const int n = static_cast<int>(points.size());
    if (options_.fit_circles) {
      if (auto circle = as_circle(points, tags, ccw)) return *circle;
    }
    // Breaks: where the CAD curve changes. A loop on one curve (or none) is split at its
    // sharpest corner and at the point farthest from it, so no run is closed on itself.
    std::vector<int> breaks;
    for (int k = 0; k < n; ++k) {
      if (tags[k] != tags[(k + n - 1) % n]) breaks.push_back(k);
    }
    if (breaks.empty()) {
      const int start = sharpest_corner(points);
      int far = start;
      for (int k = 0; k < n; ++k) {
        if ((points[k] - points[start]).squaredNorm() > (points[far] - points[start]).squaredNorm())
          far = k;
      }
      breaks = {std::min(start, far), std::max(start, far)};
    }
    Contour out;
    for (size_t b = 0; b < breaks.size(); ++b) {
      const int from = breaks[b];
      const int to = breaks[(b + 1) % breaks.size()];
      std::vector<Vector2d> run;
      for (int k = from;; k = (k + 1) % n) {
        run.push_back(points[k]);
        if (k == to && run.size() > 1) break;
      }
      append_run(run, tags[from], out, warnings);
    }
    merge_collinear_lines(out);
    return out;
  }

  // Joins straight segments that continue one another in a line (CAD edges end to end along a
  // blank's side, where bend tangent lines meet it): one segment per side, as a draughtsman
  // draws it. "In line": the middle point within a hundredth of the tolerance of the chord.
  void merge_collinear_lines(Contour& c) const {
    const double in_line = 0.01 * options_.tolerance;
    for (bool merged = true; merged && c.points.size() > 3;) {
      merged = false;
      const int n = static_cast<int>(c.points.size());
      for (int k = 0; k < n && c.points.size() > 3; ++k) {
        const int before = (k + n - 1) % n;
        if (c.bulges[before] != 0.0 || c.bulges[k] != 0.0) continue;
        const Vector2d a = c.points[before], p = c.points[k], b = c.points[(k + 1) % n];
        const Vector2d chord = b - a;
        const double length = chord.norm();
        if (!(length > 0.0) || (p - a).dot(chord) <= 0.0 || (b - p).dot(chord) <= 0.0) continue;
        if (std::abs(cross2(chord, p - a)) / length > in_line) continue;
        c.points.erase(c.points.begin() + k);
        c.bulges.erase(c.bulges.begin() + k);
        merged = true;
        break;
      }
    }
  }

  // An open chain of CAD face boundary edges.
  Contour simplify_open(const std::vector<Vector2d>& points,
                        std::vector<std::string>& warnings) const {
    Contour out;
    out.closed = false;
    append_run(points, -1, out, warnings, /*check_midpoints=*/false);
    out.points.push_back(points.back());
    return out;
  }

 private:
  std::optional<Contour> as_circle(const std::vector<Vector2d>& points,
                                   const std::vector<int>& tags, bool ccw) const {
    const bool none_tagged = std::all_of(tags.begin(), tags.end(), [](int t) { return t < 0; });
    const bool all_circle = std::all_of(tags.begin(), tags.end(), [&](int t) {
      return t >= 0 && mesh_.curves[t].kind == CurveKind::circle;
    });
    // Untagged loops must be round including their chords, and have enough points for that
    // to mean something; CAD circles pass through their vertices, but a coarse one (a square
    // of four points on the circle) must be round including its chords too, or the written
    // circle would be far from the flat boundary.
    if (!(all_circle || (none_tagged && points.size() >= 8))) return std::nullopt;
    const CircleFit fit = fit_circle(points, none_tagged || points.size() < 8);
    if (!(fit.max_deviation <= options_.tolerance)) return std::nullopt;
    return circle_contour(fit.centre, fit.radius, ccw);
  }

  static int sharpest_corner(const std::vector<Vector2d>& p) {
    const int n = static_cast<int>(p.size());
    int best = 0;
    double best_turn = -1.0;
    for (int k = 0; k < n; ++k) {
      const Vector2d in = p[k] - p[(k + n - 1) % n];
      const Vector2d out = p[(k + 1) % n] - p[k];
      const double turn = std::abs(std::atan2(cross2(in, out), in.dot(out)));
      if (turn > best_turn + 1e-12) {
        best_turn = turn;
        best = k;
      }
    }
    return best;
  }

  void append_run(const std::vector<Vector2d>& run, int curve, Contour& out,
                  std::vector<std::string>& warnings,
                  std::optional<bool> check_midpoints = std::nullopt) const {
    const CurveKind kind = curve >= 0 ? mesh_.curves[curve].kind : CurveKind::unknown;
    if (kind == CurveKind::line) {
      const double bend = deviation_from_chord(run);
      if (bend <= options_.tolerance) {
        out.points.push_back(run.front());
        out.bulges.push_back(0.0);
        return;
      }
      warnings.push_back(fmt::format(
          "straight CAD edge {} bends by {:.3g} mm in the flat pattern (the surface is not "
          "developable there); it is written as the curve it became",
          mesh_.curves[curve].cad_edge, bend));
    }
    FitOptions fit;
    fit.tolerance = options_.tolerance;
    fit.arcs = options_.fit_arcs;
    // Vertices on a CAD curve lie on the true curve, chords do not; a CAD line that bent in the
    // flat pattern is no CAD curve any more, so its fit must follow the chords like an untagged
    // run.
    fit.check_midpoints = check_midpoints.value_or(curve < 0 || kind == CurveKind::line);
    const FittedRun fitted = fit_lines_and_arcs(run, fit);
    for (size_t s = 0; s < fitted.bulges.size(); ++s) {
      out.points.push_back(run[fitted.breaks[s]]);
      out.bulges.push_back(fitted.bulges[s]);
    }
  }

 public:
  int curve_of(int a, int b) const {
    const auto it = curve_of_edge_.find(undirected_key(a, b));
    return it == curve_of_edge_.end() ? -1 : it->second;
  }

 private:
  const TriMesh& mesh_;
  const ContourOptions& options_;
  std::unordered_map<std::uint64_t, int> curve_of_edge_;
};

// Chains of interior edges where two different CAD faces meet, per component; each chain runs
// between one pair of faces.
struct FaceChain {
  int face_a, face_b;
  std::vector<int> vertices;
};
std::vector<std::vector<FaceChain>> face_boundary_chains(const TriMesh& real,
                                                         const Eigen::VectorXi& comp,
                                                         int components) {
  std::map<std::uint64_t, std::vector<int>> tris_of_edge;
  for (int t = 0; t < real.triangle_count(); ++t) {
    for (int k = 0; k < 3; ++k)
      tris_of_edge[undirected_key(real.F(t, k), real.F(t, (k + 1) % 3))].push_back(t);
  }
  // Per face pair, the adjacency of its edges and the component of its vertices.
  struct PairEdges {
    std::map<int, std::vector<int>> next;
    int component = 0;
  };
  std::map<std::pair<int, int>, PairEdges> pairs;
  for (const auto& [key, tris] : tris_of_edge) {
    if (tris.size() != 2) continue;
    const int fa = real.face_tags(tris[0]);
    const int fb = real.face_tags(tris[1]);
    if (fa < 0 || fb < 0 || fa == fb) continue;
    const int a = static_cast<int>(key >> 32);
    const int b = static_cast<int>(key & 0xffffffffu);
    PairEdges& edges = pairs[{std::min(fa, fb), std::max(fa, fb)}];
    edges.next[a].push_back(b);
    edges.next[b].push_back(a);
    edges.component = comp(tris[0]);
  }
  std::vector<std::vector<FaceChain>> chains(static_cast<size_t>(components));
  for (auto& pair : pairs) {
    const std::pair<int, int> faces = pair.first;
    const int component = pair.second.component;
    auto& next = pair.second.next;
    std::map<std::uint64_t, bool> used;
    auto walk = [&](int start, int second) {
      std::vector<int> chain = {start};
      int prev = start;
      int cur = second;
      used[undirected_key(start, second)] = true;
      while (true) {
        chain.push_back(cur);
        if (cur == start || next[cur].size() != 2) break;
        const int after = next[cur][0] == prev ? next[cur][1] : next[cur][0];
        if (used[undirected_key(cur, after)]) break;
        used[undirected_key(cur, after)] = true;
        prev = cur;
        cur = after;
      }
      chains[component].push_back({faces.first, faces.second, std::move(chain)});
    };
    // Open chains start at ends and junctions; what is left are closed cycles.
    for (int pass = 0; pass < 2; ++pass) {
      for (const auto& [v, adjacent] : next) {
        if (pass == 0 && adjacent.size() == 2) continue;
        for (int w : adjacent) {
          if (!used[undirected_key(v, w)]) walk(v, w);
        }
      }
    }
  }
  return chains;
}

// Refuses a sheet that lies mirrored in the flat pattern: its triangles' area adds up clockwise.
void refuse_mirrored(const TriMesh& real, const UV& uv, const Eigen::VectorXi& comp,
                     int components) {
  std::vector<double> area(static_cast<size_t>(components), 0.0);
  for (int t = 0; t < real.triangle_count(); ++t) area[comp(t)] += triangle_area(uv, real.F.row(t));
  for (int c = 0; c < components; ++c) {
    if (!(area[c] > 0.0)) {
      throw Error(
          fmt::format("blank {} lies mirrored in the flat pattern (its triangles run clockwise); "
                      "orient the blanks first so the sheet's front faces up",
                      c),
          ErrorCode::folded);
    }
  }
}

// A boundary loop in flat coordinates: `tags[k]` the CAD curve of the edge from points[k].
struct FlatLoop {
  std::vector<Vector2d> points;
  std::vector<int> tags;
  double area;
};

// The boundary loops of each blank, without flat edges of no length (below 1e-12 of `scale`).
std::vector<std::vector<FlatLoop>> flat_loops(const TriMesh& real, const UV& uv,
                                              const Eigen::VectorXi& comp, int components,
                                              const LoopSimplifier& simplifier, double scale) {
  std::unordered_map<std::uint64_t, int> tri_of_halfedge;
  for (int t = 0; t < real.triangle_count(); ++t) {
    for (int k = 0; k < 3; ++k)
      tri_of_halfedge[directed_key(real.F(t, k), real.F(t, (k + 1) % 3))] = t;
  }
  std::vector<std::vector<FlatLoop>> loops(static_cast<size_t>(components));
  for (const std::vector<int>& loop : boundary_loops(real)) {
    if (loop.size() < 2) continue;
    const int c = comp(tri_of_halfedge.at(directed_key(loop[0], loop[1])));
    FlatLoop r;
    const int n = static_cast<int>(loop.size());
    for (int k = 0; k < n; ++k) {
      const Vector2d p = uv.row(loop[k]).transpose();
      const int tag = simplifier.curve_of(loop[k], loop[(k + 1) % n]);
      // A zero-length flat edge is dropped; the edge after it keeps its own CAD curve.
      if (!r.points.empty() && (p - r.points.back()).norm() <= 1e-12 * scale) {
        r.tags.back() = tag;
        continue;
      }
      r.points.push_back(p);
      r.tags.push_back(tag);
    }
    if (r.points.size() > 1 && (r.points.back() - r.points.front()).norm() <= 1e-12 * scale) {
      r.points.pop_back();
      r.tags.pop_back();
    }
    if (r.points.size() < 3) {
      throw Error(
          fmt::format("blank {} has a boundary loop that collapsed to {} point(s) in the flat "
                      "pattern; the flattening is degenerate there",
                      c, r.points.size()),
          ErrorCode::folded);
    }
    r.area = polygon_area(r.points);
    loops[c].push_back(std::move(r));
  }
  return loops;
}

// The blank's outer contour (its one counter-clockwise loop, the largest) and holes, simplified
// and checked; `name` begins the messages.
void simplify_contours(Blank& blank, const std::vector<FlatLoop>& loops,
                       const LoopSimplifier& simplifier, double tolerance,
                       const std::string& name) {
  const auto outer =
      std::max_element(loops.begin(), loops.end(),
                       [](const FlatLoop& a, const FlatLoop& b) { return a.area < b.area; });
  if (outer == loops.end() || !(outer->area > 0.0)) {
    throw Error(name +
                    " has no outer boundary in the flat pattern (is the sheet closed?); "
                    "cut it open along a seam first",
                ErrorCode::closed_surface);
  }
  for (auto it = loops.begin(); it != loops.end(); ++it) {
    if (it == outer) continue;
    if (it->area >= 0.0) {
      throw Error(fmt::format("{}: a second outer boundary near ({:.3f}, {:.3f}) mm means the flat "
                              "pattern overlaps itself; it cannot be cut from one sheet",
                              name, it->points[0].x(), it->points[0].y()),
                  ErrorCode::folded);
    }
  }
  blank.outer = simplifier.simplify_closed(outer->points, outer->tags, true, blank.warnings);
  for (auto it = loops.begin(); it != loops.end(); ++it) {
    if (it != outer)
      blank.holes.push_back(
          simplifier.simplify_closed(it->points, it->tags, false, blank.warnings));
  }
  check_blank(blank, tolerance, name);
}

// Each blank's face lines: the chains where two CAD faces meet, as open curves.
void add_face_lines(std::vector<Blank>& blanks, const TriMesh& real, const UV& uv,
                    const Eigen::VectorXi& comp, int components, const LoopSimplifier& simplifier,
                    double scale) {
  const auto chains = face_boundary_chains(real, comp, components);
  for (int c = 0; c < components; ++c) {
    for (const FaceChain& chain : chains[c]) {
      std::vector<Vector2d> points;
      for (int v : chain.vertices) points.push_back(uv.row(v).transpose());
      auto add = [&](std::vector<Vector2d> run) {
        blanks[c].face_lines.push_back(
            {simplifier.simplify_open(run, blanks[c].warnings), chain.face_a, chain.face_b});
      };
      if ((points.back() - points.front()).norm() <= 1e-12 * scale && points.size() > 2) {
        // A closed loop: written as two open halves so every run has two ends.
        const size_t half = points.size() / 2;
        add({points.begin(), points.begin() + half + 1});
        add({points.begin() + half, points.end()});
      } else {
        add(points);
      }
    }
  }
}

}  // namespace

std::vector<Blank> extract_blanks(const TriMesh& mesh, const UV& uv,
                                  const ContourOptions& options) {
  export_detail::check_flat_pattern(mesh, uv, "write");
  if (!(options.tolerance > 0.0)) {
    throw Error(
        fmt::format("the chordal tolerance must be positive (got {} mm)", options.tolerance),
        ErrorCode::bad_option);
  }
  const TriMesh real = real_triangles(mesh);
  if (real.triangle_count() == 0) {
    throw Error("the mesh has no triangles besides hole fillers, so there is no blank to write",
                ErrorCode::bad_mesh);
  }
  int components = 0;
  const Eigen::VectorXi comp = triangle_components(real, &components);
  refuse_mirrored(real, uv, comp, components);

  std::vector<Blank> blanks(static_cast<size_t>(components));
  for (int c = 0; c < components; ++c) blanks[c].component = c;
  const LoopSimplifier simplifier(real, options);
  const double scale = 1.0 + uv.cwiseAbs().maxCoeff();
  const std::vector<std::vector<FlatLoop>> loops =
      flat_loops(real, uv, comp, components, simplifier, scale);
  for (int c = 0; c < components; ++c) {
    simplify_contours(blanks[c], loops[c], simplifier, options.tolerance,
                      fmt::format("blank {}", c));
  }
  if (options.face_lines) add_face_lines(blanks, real, uv, comp, components, simplifier, scale);
  return blanks;
}

}  // namespace blankflat
