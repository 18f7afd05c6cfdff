// place_bend_labels: where each bend line's label fits on its blank, clear of the contours, the
// bend lines and the labels placed before it.

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "export/bend_lines.hpp"

namespace blankflat {

using Eigen::Vector2d;

namespace {

// Inside the outer contour and outside every hole.
bool on_sheet(const std::vector<std::vector<Vector2d>>& outer_then_holes, const Vector2d& p) {
  if (!inside(p, outer_then_holes[0])) return false;
  for (size_t h = 1; h < outer_then_holes.size(); ++h) {
    if (inside(p, outer_then_holes[h])) return false;
  }
  return true;
}

// The area a label covers: its baseline's middle, reading direction, up direction and size.
struct LabelBox {
  Vector2d at, u, v;
  double half_width, height;
  bool covers(const Vector2d& p) const {
    const Vector2d d = p - at;
    return std::abs(d.dot(u)) <= half_width && d.dot(v) >= 0.0 && d.dot(v) <= height;
  }
  std::array<Vector2d, 5> points() const {
    return {at - u * half_width, at + u * half_width, at - u * half_width + v * height,
            at + u * half_width + v * height, at + v * (0.5 * height)};
  }
};

// `lines` are the blank's bend lines drawn, which no label may cover either.
std::optional<LabelPlace> place_label(const Blank& blank, const BendLine& line,
                                      const std::vector<std::vector<Vector2d>>& sheet,
                                      const std::vector<std::array<Vector2d, 2>>& lines,
                                      std::vector<LabelBox>& taken) {
  // UTF-8 characters: every byte but continuation bytes starts one.
  const auto characters =
      static_cast<int>(std::count_if(line.label.begin(), line.label.end(), [](char c) {
        return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
      }));
  Vector2d along = line.end - line.start;
  const double length = along.norm();
  if (!(length > 0.0) || characters <= 0) return std::nullopt;
  along /= length;
  const Vector2d across(-along.y(), along.x());
  const auto [lo, hi] = bounding_box(blank.outer);
  constexpr double kWidthPerCharacter = 0.65;  // of the height, a little wider than most sans fonts
  // Reads left to right, or upwards where it runs within a micro-radian of vertical.
  const auto readable = [](Vector2d u) {
    return (std::abs(u.x()) <= 1e-6 ? u.y() < 0.0 : u.x() < 0.0) ? Vector2d(-u) : u;
  };
  // Whether a label of `height` whose baseline runs along `u` from its middle `at`, its top
  // towards `v`, lies on the sheet, clear of every contour and of the labels placed before
  // (then it takes its place).
  const auto fits = [&](const Vector2d& at, const Vector2d& u, const Vector2d& v, double height) {
    const LabelBox box{at, u, v, 0.5 * kWidthPerCharacter * characters * height, height};
    for (int i = 0; i <= 4; ++i) {
      for (int j = 0; j <= 2; ++j) {
        const Vector2d p = at + u * box.half_width * (i / 2.0 - 1.0) + v * height * (j / 2.0);
        if (!on_sheet(sheet, p)) return false;
        for (const LabelBox& other : taken) {
          if (other.covers(p)) return false;
        }
      }
    }
    for (const LabelBox& other : taken) {
      for (const Vector2d& p : other.points()) {
        if (box.covers(p)) return false;
      }
    }
    for (const std::vector<Vector2d>& contour : sheet) {
      for (const Vector2d& p : contour) {
        if (box.covers(p)) return false;
      }
    }
    // Points a quarter of the height apart: no line crosses the box between two of them.
    for (const auto& [from, to] : lines) {
      const int steps = 1 + static_cast<int>((to - from).norm() / (0.25 * height));
      for (int k = 0; k <= steps; ++k) {
        if (box.covers(from + (to - from) * (static_cast<double>(k) / steps))) return false;
      }
    }
    taken.push_back(box);
    return true;
  };
  // As large as a note of the part, and at least 2.5 mm (the smallest lettering drawings use)
  // where it fits: along the line, else across it, at its middle or nearer an end (a hole may
  // lie across the middle), on either side; smaller than 2.5 mm only where neither fits.
  const double largest = std::clamp(0.03 * (hi - lo).maxCoeff(), 2.5, 20.0);
  constexpr double kReadable = 2.5;
  const Vector2d middle = 0.5 * (line.start + line.end);
  const auto place = [&](bool parallel, double height) -> std::optional<LabelPlace> {
    const double half_width = 0.5 * kWidthPerCharacter * characters * height;
    const double clear = 0.5 * line.width + 0.4 * height;  // beyond the bend's tangent lines
    for (const double shift : {0.0, -0.25, 0.25, -0.4, 0.4}) {
      const Vector2d on_line = middle + along * shift * length;
      for (const double side : {1.0, -1.0}) {
        // The text's top lies a quarter turn counter-clockwise from its reading direction, as
        // every drawing program sets it.
        const Vector2d u = parallel ? readable(along) : readable(across * side);
        const Vector2d v(-u.y(), u.x());
        Vector2d at;
        if (parallel) {
          // The baseline clears the tangent line by 0.4 of the height on one side; on the
          // other, the top does.
          at = on_line + v * (side > 0.0 ? clear : -clear - height);
        } else {
          at = on_line + across * side * (clear + half_width) - v * (0.5 * height);
        }
        if (fits(at, u, v, height))
          return LabelPlace{at, std::atan2(u.y(), u.x()) * 180.0 / M_PI, height};
      }
    }
    return std::nullopt;
  };
  for (const bool parallel : {true, false}) {
    for (double height = largest; height >= kReadable - 1e-9; height *= 0.9) {
      if (const auto found = place(parallel, height)) return found;
    }
  }
  for (double height = kReadable * 0.9; height >= 0.2 * kReadable; height *= 0.9) {
    for (const bool parallel : {true, false}) {
      if (const auto found = place(parallel, height)) return found;
    }
  }
  return std::nullopt;
}

}  // namespace

std::vector<std::optional<LabelPlace>> place_bend_labels(const Blank& blank) {
  std::vector<std::vector<Vector2d>> sheet = {tessellate(blank.outer, 1e-3)};
  for (const Contour& hole : blank.holes) sheet.push_back(tessellate(hole, 1e-3));
  std::vector<std::array<Vector2d, 2>> lines;
  for (const BendLine& line : blank.bend_lines) {
    for (const auto& piece : drawn_pieces(line)) lines.push_back(piece);
  }
  std::vector<LabelBox> taken;
  std::vector<std::optional<LabelPlace>> places;
  for (const BendLine& line : blank.bend_lines)
    places.push_back(place_label(blank, line, sheet, lines, taken));
  return places;
}

}  // namespace blankflat
