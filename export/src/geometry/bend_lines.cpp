#include "export/bend_lines.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "core/error.hpp"
#include "core/union_find.hpp"

namespace blankflat {

using Eigen::Vector2d;
using Eigen::Vector3d;
using UV = VertexUV;

namespace {

Vector3d position(const TriMesh& mesh, int v) { return mesh.V.row(v).transpose(); }

Vector3d area_normal(const TriMesh& mesh, int t) {
  const Vector3d p0 = position(mesh, mesh.F(t, 0));
  return (position(mesh, mesh.F(t, 1)) - p0).cross(position(mesh, mesh.F(t, 2)) - p0);
}

Vector3d centroid(const TriMesh& mesh, int t) {
  return (position(mesh, mesh.F(t, 0)) + position(mesh, mesh.F(t, 1)) +
          position(mesh, mesh.F(t, 2))) /
         3.0;
}

// The part of p's offset from the axis that is perpendicular to it.
Vector3d radial(const FaceChart& chart, const Vector3d& p) {
  const Vector3d d = p - chart.origin;
  return d - d.dot(chart.direction) * chart.direction;
}

// Each vertex's position across the bend: its angle about the axis (measured from the middle
// of the face's radial directions, so a sweep up to 360 degrees does not wrap), or for a strip
// its offset along the stretch direction.
std::unordered_map<int, double> across_bend(const TriMesh& mesh, const FaceChart& chart,
                                            const std::vector<int>& vertices) {
  std::unordered_map<int, double> across;
  if (chart.kind == FaceChart::Kind::stretch) {
    for (int v : vertices) across[v] = position(mesh, v).dot(chart.direction);
    return across;
  }
  Vector3d reference = Vector3d::Zero();
  for (int v : vertices) reference += radial(chart, position(mesh, v)).normalized();
  reference.normalize();
  for (int v : vertices) {
    const Vector3d r = radial(chart, position(mesh, v));
    across[v] = std::atan2(chart.direction.dot(reference.cross(r)), reference.dot(r));
  }
  return across;
}

// A curved bend is up when the front normals point towards its axis (the front is concave).
// A strip has no curvature to read: there the flange beyond it is up when it leans towards the
// front normal of the flange before it.
bool bends_up(const TriMesh& mesh, const FaceChart& chart, const std::vector<int>& triangles,
              const std::unordered_map<int, double>& across, double middle) {
  if (chart.kind != FaceChart::Kind::stretch) {
    double outward = 0.0;
    for (int t : triangles)
      outward += area_normal(mesh, t).dot(radial(chart, centroid(mesh, t)).normalized());
    return outward < 0.0;
  }
  const Eigen::VectorXi& tags = mesh.face_tags;
  const int face = tags(triangles.front());
  Vector3d normal_before = Vector3d::Zero(), after = Vector3d::Zero(), strip = Vector3d::Zero();
  int after_count = 0;
  for (const auto& [v, s] : across) strip += position(mesh, v) / static_cast<double>(across.size());
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    if (tags(t) == face || tags(t) == kFillerTag) continue;
    for (int k = 0; k < 3; ++k) {
      const auto it = across.find(mesh.F(t, k));
      if (it == across.end()) continue;
      if (it->second < middle) {
        normal_before += area_normal(mesh, t);
      } else {
        after += centroid(mesh, t);
        ++after_count;
      }
      break;
    }
  }
  if (after_count == 0) return true;
  return normal_before.dot(after / after_count - strip) > 0.0;
}

bool same_bend(const FaceChart& a, const FaceChart& b, const SheetBend& p, const SheetBend& q) {
  const double size = 1.0 + a.origin.norm() + p.inner_radius;
  const auto near = [&](double x, double y) {
    return std::abs(x - y) <= 1e-6 * (1.0 + std::abs(x));
  };
  if (a.kind != b.kind || a.kind == FaceChart::Kind::stretch || p.shape != q.shape) return false;
  if (!near(p.angle_deg, q.angle_deg) || !near(p.inner_radius, q.inner_radius) ||
      !near(a.radius, b.radius))
    return false;
  if (std::abs(a.direction.dot(b.direction)) < 1.0 - 1e-9) return false;
  if (a.kind == FaceChart::Kind::cone) {
    return (a.origin - b.origin).norm() <= 1e-6 * size && near(a.sin_half_angle, b.sin_half_angle);
  }
  return radial(a, b.origin).norm() <= 1e-6 * size;
}

std::string label_of(const SheetBend& bend, bool up) {
  // To the micrometre: a sharp bend is R0, never R8.882e-16.
  return fmt::format("{} {:.4g}\u00b0 R{:.4g}", up ? "UP" : "DOWN", bend.angle_deg,
                     std::round(bend.inner_radius * 1e3) / 1e3 + 0.0);
}

// The parts of segment a-b inside the closed polygon, as parameters [s0, s1] along it, in order.
std::vector<std::array<double, 2>> spans_inside(const Vector2d& a, const Vector2d& b,
                                                const std::vector<Vector2d>& polygon) {
  std::vector<double> cuts = {0.0, 1.0};
  const Vector2d d = b - a;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Vector2d p = polygon[i], q = polygon[(i + 1) % polygon.size()], e = q - p;
    const double denominator = d.x() * e.y() - d.y() * e.x();
    if (std::abs(denominator) < 1e-12) continue;
    const Vector2d w = p - a;
    const double s = (w.x() * e.y() - w.y() * e.x()) / denominator;
    const double u = (w.x() * d.y() - w.y() * d.x()) / denominator;
    if (s > 0.0 && s < 1.0 && u >= 0.0 && u <= 1.0) cuts.push_back(s);
  }
  std::sort(cuts.begin(), cuts.end());
  std::vector<std::array<double, 2>> spans;
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    if (!inside(a + 0.5 * (cuts[i] + cuts[i + 1]) * d, polygon)) continue;
    if (!spans.empty() && spans.back()[1] == cuts[i]) {
      spans.back()[1] = cuts[i + 1];
    } else {
      spans.push_back({cuts[i], cuts[i + 1]});
    }
  }
  return spans;
}

// The pieces of a group of bends on one axis that touch each other (the faces of one bend
// that a cut splits touch; two tabs bent on one line, either side of a gap, do not).
std::vector<std::vector<int>> connected_pieces(
    const std::vector<int>& group, const std::vector<SheetBend>& bends, const TriMesh& mesh,
    const std::unordered_map<int, std::vector<int>>& triangles_of_face) {
  UnionFind touching(static_cast<int>(group.size()));
  std::unordered_map<int, int> first_with_vertex;
  for (size_t i = 0; i < group.size(); ++i) {
    for (int t : triangles_of_face.at(bends[group[i]].face)) {
      for (int k = 0; k < 3; ++k) {
        const auto [it, added] = first_with_vertex.emplace(mesh.F(t, k), static_cast<int>(i));
        if (!added) touching.unite(it->second, static_cast<int>(i));
      }
    }
  }
  std::vector<std::vector<int>> pieces;
  std::unordered_map<int, size_t> piece_of_root;
  for (size_t i = 0; i < group.size(); ++i) {
    const auto [it, added] =
        piece_of_root.emplace(touching.find(static_cast<int>(i)), pieces.size());
    if (added) pieces.emplace_back();
    pieces[it->second].push_back(group[i]);
  }
  return pieces;
}

}  // namespace

bool is_bend_tangent(const Blank& blank, const FaceLine& line) {
  return std::any_of(blank.bend_lines.begin(), blank.bend_lines.end(), [&](const BendLine& bend) {
    return std::any_of(bend.faces.begin(), bend.faces.end(),
                       [&](int f) { return f == line.face_a || f == line.face_b; });
  });
}

namespace {

// The bends in groups, one per bend: the faces of one bend have the same angle and radius about
// the same axis. Each group has the chart of its first face.
struct BendGroups {
  std::vector<std::vector<int>> members;
  std::vector<const FaceChart*> charts;
};

BendGroups group_bends(const TriMesh& mesh, const std::vector<SheetBend>& bends,
                       const std::unordered_map<int, std::vector<int>>& triangles_of_face) {
  BendGroups groups;
  for (size_t b = 0; b < bends.size(); ++b) {
    const auto chart = std::find_if(mesh.charts.begin(), mesh.charts.end(),
                                    [&](const FaceChart& c) { return c.face == bends[b].face; });
    if (chart == mesh.charts.end() || !triangles_of_face.count(bends[b].face)) continue;
    size_t g = 0;
    for (; g < groups.members.size(); ++g) {
      if (same_bend(*groups.charts[g], *chart, bends[groups.members[g].front()], bends[b])) break;
    }
    if (g == groups.members.size()) {
      groups.members.emplace_back();
      groups.charts.push_back(&*chart);
    }
    groups.members[g].push_back(static_cast<int>(b));
  }
  return groups;
}

// A group's line in the flat pattern, with its width, direction and label: fitted to the points
// where the middle of the bend crosses its flat triangles' edges. None when the group has no
// extent across the bend or the middle crosses fewer than two edges.
std::optional<BendLine> measure_bend_line(
    const std::vector<int>& group, const FaceChart& chart, const std::vector<SheetBend>& bends,
    const TriMesh& mesh, const UV& uv,
    const std::unordered_map<int, std::vector<int>>& triangles_of_face) {
  const SheetBend& bend = bends[group.front()];
  std::vector<int> triangles;
  for (int b : group) {
    const std::vector<int>& own = triangles_of_face.at(bends[b].face);
    triangles.insert(triangles.end(), own.begin(), own.end());
  }
  std::unordered_set<int> unique;
  for (int t : triangles) {
    for (int k = 0; k < 3; ++k) unique.insert(mesh.F(t, k));
  }
  const std::vector<int> vertices(unique.begin(), unique.end());
  const std::unordered_map<int, double> across = across_bend(mesh, chart, vertices);
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& [v, s] : across) {
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  const double middle = 0.5 * (lo + hi);
  if (!(hi > lo)) return std::nullopt;

  // Where the middle iso-line crosses the flat triangles' edges.
  std::vector<Vector2d> cut;
  for (int t : triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.F(t, k), c = mesh.F(t, (k + 1) % 3);
      const double fa = across.at(a) - middle, fc = across.at(c) - middle;
      if ((fa < 0.0) == (fc < 0.0)) continue;
      const double s = fa / (fa - fc);
      cut.push_back(uv.row(a).transpose() + s * (uv.row(c) - uv.row(a)).transpose());
    }
  }
  if (cut.size() < 2) return std::nullopt;
  Vector2d mean = Vector2d::Zero();
  for (const Vector2d& p : cut) mean += p / static_cast<double>(cut.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Vector2d& p : cut) scatter += (p - mean) * (p - mean).transpose();
  // The principal direction of a symmetric 2x2 matrix, in closed form.
  const double angle = 0.5 * std::atan2(2.0 * scatter(0, 1), scatter(0, 0) - scatter(1, 1));
  const Vector2d direction(std::cos(angle), std::sin(angle));
  double first = INFINITY, last = -INFINITY;
  for (const Vector2d& p : cut) {
    first = std::min(first, (p - mean).dot(direction));
    last = std::max(last, (p - mean).dot(direction));
  }

  BendLine line;
  line.bends = group;
  for (int b : group) line.faces.push_back(bends[b].face);
  line.start = mean + first * direction;
  line.end = mean + last * direction;
  const Vector2d normal(-direction.y(), direction.x());
  double near = INFINITY, far = -INFINITY;
  for (int v : vertices) {
    near = std::min(near, (uv.row(v).transpose() - mean).dot(normal));
    far = std::max(far, (uv.row(v).transpose() - mean).dot(normal));
  }
  line.width = far - near;
  line.up = bends_up(mesh, chart, triangles, across, middle);
  line.label = label_of(bend, line.up);
  return line;
}

// A line whose middle lies on no blank, of one face whose zone notches cut (a bend trimmed short
// over part of its length): its pieces on the blank that holds most of it, if one holds 1 um.
void place_notched_line(BendLine line, const std::vector<std::vector<Vector2d>>& outlines,
                        std::vector<Blank>& blanks) {
  size_t best = outlines.size();
  double most = 0.0;
  std::vector<std::array<double, 2>> spans;
  for (size_t o = 0; o < outlines.size(); ++o) {
    const auto own = spans_inside(line.start, line.end, outlines[o]);
    double inside_length = 0.0;
    for (const auto& [s0, s1] : own) inside_length += s1 - s0;
    if (inside_length > most) {
      most = inside_length;
      best = o;
      spans = own;
    }
  }
  if (best == outlines.size() || most * (line.end - line.start).norm() < 1e-3) return;
  for (const auto& [s0, s1] : spans) {
    line.pieces.push_back(
        {line.start + s0 * (line.end - line.start), line.start + s1 * (line.end - line.start)});
  }
  blanks[best].bend_lines.push_back(line);
}

// Each blank's bend lines in the order of their middles, by x and then by y.
void order_bend_lines(std::vector<Blank>& blanks) {
  for (Blank& blank : blanks) {
    std::sort(blank.bend_lines.begin(), blank.bend_lines.end(),
              [](const BendLine& p, const BendLine& q) {
                const Vector2d a = 0.5 * (p.start + p.end), b = 0.5 * (q.start + q.end);
                if (std::abs(a.x() - b.x()) > 1e-6) return a.x() < b.x();
                return a.y() < b.y();
              });
  }
}

}  // namespace

void locate_bend_lines(std::vector<Blank>& blanks, const TriMesh& mesh, const UV& uv,
                       const std::vector<SheetBend>& bends) {
  if (uv.rows() != mesh.V.rows()) {
    throw Error(fmt::format("the flat positions have {} rows but the mesh has {} vertices",
                            uv.rows(), mesh.V.rows()));
  }
  if (mesh.face_tags.size() != mesh.F.rows() || bends.empty()) return;
  std::unordered_map<int, std::vector<int>> triangles_of_face;
  for (int t = 0; t < mesh.triangle_count(); ++t) triangles_of_face[mesh.face_tags(t)].push_back(t);
  std::vector<std::vector<Vector2d>> outlines;
  for (const Blank& blank : blanks) outlines.push_back(tessellate(blank.outer, 1e-3));
  BendGroups groups = group_bends(mesh, bends, triangles_of_face);

  // Groups grow as they are worked: a group whose line falls outside every blank is split into
  // the pieces that touch, each a bend of its own, once.
  std::vector<char> split(groups.members.size(), 0);
  for (size_t g = 0; g < groups.members.size(); ++g) {
    const std::vector<int> group = groups.members[g];
    const FaceChart* chart = groups.charts[g];
    const std::optional<BendLine> line =
        measure_bend_line(group, *chart, bends, mesh, uv, triangles_of_face);
    if (!line) continue;
    const Vector2d midpoint = 0.5 * (line->start + line->end);
    const auto blank = std::find_if(outlines.begin(), outlines.end(),
                                    [&](const auto& outline) { return inside(midpoint, outline); });
    if (blank != outlines.end()) {
      blanks[static_cast<size_t>(blank - outlines.begin())].bend_lines.push_back(*line);
      continue;
    }
    if (!split[g] && group.size() > 1) {
      const auto pieces = connected_pieces(group, bends, mesh, triangles_of_face);
      if (pieces.size() > 1) {
        for (const std::vector<int>& piece : pieces) {
          groups.members.push_back(piece);
          groups.charts.push_back(chart);
          split.push_back(1);
        }
        continue;
      }
    }
    place_notched_line(*line, outlines, blanks);
  }
  order_bend_lines(blanks);
}

std::vector<std::array<Vector2d, 2>> drawn_pieces(const BendLine& line) {
  if (!line.pieces.empty()) return line.pieces;
  return {{line.start, line.end}};
}

BendFigures bend_figures(const SheetBend& bend, double thickness) {
  const double angle = bend.angle_deg * M_PI / 180.0;
  BendFigures figures;
  figures.allowance_mm = angle * (bend.inner_radius + bend.k_factor * thickness);
  if (bend.angle_deg < 180.0 - 1e-9) {
    figures.deduction_mm =
        2.0 * (bend.inner_radius + thickness) * std::tan(0.5 * angle) - figures.allowance_mm;
  }
  return figures;
}

}  // namespace blankflat
