#include "element_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "core/error.hpp"
#include "core/number_text.hpp"
#include "core/union_find.hpp"
#include "numerics/ordering.hpp"

namespace blankflat::flatten_detail {

namespace {

/// Counting sort of the triangle sides by smaller end, then a sort of each (short) bucket by
/// larger end: linear in the mesh size, where sorting all sides at once is not.
Edges edges_of(int n, const std::vector<std::array<int, 3>>& F) {
  const int m = static_cast<int>(F.size());
  std::vector<int> bucket(n + 1, 0);
  for (const auto& f : F)
    for (int k = 0; k < 3; ++k) ++bucket[std::min(f[k], f[(k + 1) % 3]) + 1];
  for (int v = 0; v < n; ++v) bucket[v + 1] += bucket[v];
  std::vector<std::pair<int, int>> sides(3 * static_cast<std::size_t>(m));  // (larger end, side)
  std::vector<int> fill(bucket.begin(), bucket.end() - 1);
  for (int t = 0; t < m; ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = F[t][k], b = F[t][(k + 1) % 3];
      sides[fill[std::min(a, b)]++] = {std::max(a, b), 3 * t + k};
    }
  Edges e;
  e.start.assign(n + 1, 0);
  e.of.resize(m);
  e.larger.reserve(3 * static_cast<std::size_t>(m) / 2 + n);
  e.uses.reserve(e.larger.capacity());
  for (int v = 0; v < n; ++v) {
    const auto first = sides.begin() + bucket[v], last = sides.begin() + bucket[v + 1];
    std::sort(first, last);
    for (auto it = first; it != last; ++it) {
      if (it == first || it->first != (it - 1)->first) {
        e.larger.push_back(it->first);
        e.uses.push_back(0);
      }
      ++e.uses.back();
      e.of[it->second / 3][it->second % 3] = e.count() - 1;
    }
    e.start[v + 1] = e.count();
  }
  return e;
}

/// Number of pieces connected across edges (triangles touching at a vertex only are apart).
int piece_count(int m, const Edges& e) {
  UnionFind pieces_of(m);
  std::vector<int> first(e.count(), -1);
  int pieces = m;
  for (int t = 0; t < m; ++t)
    for (int k = 0; k < 3; ++k) {
      int& other = first[e.of[t][k]];
      if (other < 0) {
        other = t;
        continue;
      }
      if (pieces_of.unite(t, other)) --pieces;
    }
  return pieces;
}

}  // namespace

void check_options(const FlattenOptions& o) {
  auto fail = [](const std::string& what) {
    throw Error("flatten: " + what, ErrorCode::bad_option);
  };
  if (!(o.youngs_modulus > 0) || !std::isfinite(o.youngs_modulus))
    fail("Young's modulus must be positive (got " + number_text(o.youngs_modulus) + " N/mm^2)");
  if (!(o.poisson >= 0 && o.poisson < 0.5))
    fail("Poisson ratio must be in [0, 0.5) (got " + number_text(o.poisson) + ")");
  if (!(o.thickness > 0) || !std::isfinite(o.thickness))
    fail("thickness must be positive (got " + number_text(o.thickness) + " mm)");
  if (!(o.filler_stiffness > 0) || !std::isfinite(o.filler_stiffness))
    fail("filler stiffness must be positive (got " + number_text(o.filler_stiffness) + ")");
  if (o.relaxation >= 0 && !(o.relaxation > 0 && o.relaxation <= 1))
    fail("relaxation must be in (0, 1] (got " + number_text(o.relaxation) + ")");
  if (std::isnan(o.displacement_tolerance) || std::isnan(o.force_tolerance))
    fail("tolerances must be numbers");
  if (o.max_iterations < 0) fail("the iteration cap must not be negative");
  if (o.method == FlattenMethod::onestep) {
    check_material(o.material);
    if (!(o.restraint >= 0) || !std::isfinite(o.restraint))
      fail("the draw-in restraint must be 0 or more N/mm (got " + number_text(o.restraint) + ")");
  }
}

ElementMesh prepare(const TriMesh& mesh, const FlattenOptions& o) {
  const int nv = mesh.vertex_count(), nf = mesh.triangle_count();
  if (nv == 0 || nf == 0)
    throw Error("flatten: the mesh is empty; give a sheet with at least one triangle",
                ErrorCode::bad_mesh);
  if (!all_finite(mesh.V))
    throw Error(
        "flatten: the mesh has non-finite vertex coordinates (NaN or infinity); repair or "
        "re-export it",
        ErrorCode::bad_mesh);
  // Squared lengths of edges must stay finite: 1e9 mm (1000 km) is far beyond any sheet.
  constexpr double kMaxCoordinate = 1e9;
  if (mesh.V.cwiseAbs().maxCoeff() > kMaxCoordinate)
    throw Error(
        "flatten: vertex coordinates reach beyond 1e9 mm; the part's units or geometry are broken, "
        "re-export it in millimetres",
        ErrorCode::bad_mesh);
  if (mesh.face_tags.size() != 0 && mesh.face_tags.size() != nf)
    throw std::invalid_argument("flatten: face_tags must be empty or have one entry per triangle");
  if (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= nv)
    throw Error("flatten: a triangle refers to a vertex that does not exist; the mesh is corrupt",
                ErrorCode::bad_mesh);

  ElementMesh s;
  std::vector<int> index(nv, -1);
  for (int t = 0; t < nf; ++t)
    for (int k = 0; k < 3; ++k)
      if (index[mesh.F(t, k)] < 0) {
        index[mesh.F(t, k)] = static_cast<int>(s.original.size());
        s.original.push_back(mesh.F(t, k));
      }
  s.V.resize(static_cast<int>(s.original.size()), 3);
  for (int i = 0; i < s.n(); ++i) s.V.row(i) = mesh.V.row(s.original[i]);

  s.F.resize(nf);
  s.weight.resize(nf);
  s.real.resize(nf);
  s.ref = rest_triangles(mesh);
  std::unordered_map<int, double> stiffness_of;
  for (const FaceChart& c : mesh.charts) stiffness_of.emplace(c.face, c.stiffness);
  const bool tagged = mesh.face_tags.size() == nf;
  double edge_sum = 0.0;
  for (int t = 0; t < nf; ++t) {
    for (int k = 0; k < 3; ++k) s.F[t][k] = index[mesh.F(t, k)];
    const bool filler = is_filler(mesh, t);
    s.real[t] = !filler;
    const auto chart = tagged ? stiffness_of.find(mesh.face_tags(t)) : stiffness_of.end();
    s.weight[t] = filler ? o.filler_stiffness : chart != stiffness_of.end() ? chart->second : 1.0;
    const LocalTriangle& r = s.ref[t];
    if (r.too_thin())
      throw Error("flatten: triangle " + std::to_string(t) +
                      " is degenerate (zero area, a repeated vertex or a needle); remove "
                      "degenerate triangles first",
                  ErrorCode::bad_mesh);
    edge_sum += r.a + std::hypot(r.b, r.c) + std::hypot(r.a - r.b, r.c);
  }
  s.mean_edge = edge_sum / (3.0 * nf);
  // The blank's area and every figure are measured over real triangles: filler alone has none.
  if (std::find(s.real.begin(), s.real.end(), 1) == s.real.end())
    throw Error(
        "flatten: every triangle is hole filler, so the sheet has no material to flatten; "
        "give the part's own triangles",
        ErrorCode::bad_mesh);

  const Edges edges = edges_of(s.n(), s.F);
  if (const int pieces = piece_count(nf, edges); pieces > 1)
    throw Error("flatten: the mesh has " + std::to_string(pieces) +
                    " separate pieces; flatten each piece on its own",
                ErrorCode::bad_mesh);
  if (std::find(edges.uses.begin(), edges.uses.end(), 1) == edges.uses.end())
    throw Error(
        "flatten: the mesh is a closed surface with no boundary; cut a seam before flattening",
        ErrorCode::closed_surface);

  // Every system of the solver has the vertex graph, so one ordering serves them all, and
  // numbering the vertices by it also keeps each element's vertices close in memory.
  const std::vector<int> order = numerics::elimination_order(edges.graph());
  std::vector<int> position(s.n());
  for (int k = 0; k < s.n(); ++k) position[order[k]] = k;
  const Eigen::Matrix<double, Eigen::Dynamic, 3> V = s.V;
  const std::vector<int> original = s.original;
  for (int k = 0; k < s.n(); ++k) {
    s.V.row(k) = V.row(order[k]);
    s.original[k] = original[order[k]];
  }
  for (auto& f : s.F)
    for (int& v : f) v = position[v];
  s.edges = edges_of(s.n(), s.F);
  return s;
}

}  // namespace blankflat::flatten_detail
