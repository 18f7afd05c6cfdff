#include "export/drawing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/geometry.hpp"

namespace blankflat {

using Eigen::Vector2d;

namespace {

bool same_name(std::string_view a, std::string_view b) {
  auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; };
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(),
                                            [&](char x, char y) { return lower(x) == lower(y); });
}

}  // namespace

std::string dxf_text(const std::string& utf8) {
  std::string out;
  for (size_t i = 0; i < utf8.size();) {
    const auto c = static_cast<unsigned char>(utf8[i]);
    if (c < 0x80) {
      out += c >= 0x20 ? static_cast<char>(c) : ' ';
      ++i;
      continue;
    }
    const int extra = c >= 0xF0 ? 3 : c >= 0xE0 ? 2 : c >= 0xC0 ? 1 : 0;
    unsigned code = c & (0x3F >> extra);
    size_t k = 1;
    for (; k <= static_cast<size_t>(extra) && i + k < utf8.size(); ++k) {
      code = (code << 6) | (static_cast<unsigned char>(utf8[i + k]) & 0x3F);
    }
    out += code > 0xFFFF || extra == 0 ? std::string("?") : fmt::format("\\U+{:04X}", code);
    i += k;
  }
  return out;
}

LineStyle style_of(const Drawing& drawing, const DrawingEntity& entity) {
  return entity.style != LineStyle::by_layer
             ? entity.style
             : drawing.layers.at(static_cast<size_t>(entity.layer)).style;
}

int find_layer(const Drawing& drawing, std::string_view name) {
  for (size_t i = 0; i < drawing.layers.size(); ++i) {
    if (same_name(drawing.layers[i].name, name)) return static_cast<int>(i);
  }
  return -1;
}

Drawing moved(const Drawing& drawing, double rotation_deg, const Vector2d& offset) {
  const Vector2d turn = unit_deg(rotation_deg);
  Drawing out = drawing;
  for (DrawingEntity& e : out.entities) {
    for (Vector2d& p : e.curve.points) p = turned(p, turn) + offset;
    if (e.curve.is_circle) e.curve.centre = turned(e.curve.centre, turn) + offset;
    if (e.kind == DrawingEntity::Kind::text) {
      e.at = turned(e.at, turn) + offset;
      e.angle_deg = std::fmod(e.angle_deg + rotation_deg, 360.0);
      if (e.angle_deg < 0.0) e.angle_deg += 360.0;
    }
  }
  return out;
}

void append(Drawing& to, const Drawing& from) {
  std::vector<int> layer_of(from.layers.size());
  for (size_t i = 0; i < from.layers.size(); ++i) {
    int found = find_layer(to, from.layers[i].name);
    if (found < 0) {
      found = static_cast<int>(to.layers.size());
      to.layers.push_back(from.layers[i]);
    }
    layer_of[i] = found;
  }
  to.entities.reserve(to.entities.size() + from.entities.size());
  for (const DrawingEntity& e : from.entities) {
    to.entities.push_back(e);
    to.entities.back().layer = layer_of.at(static_cast<size_t>(e.layer));
  }
}

std::pair<Vector2d, Vector2d> bounding_box(const DrawingEntity& entity) {
  if (entity.kind != DrawingEntity::Kind::text) return bounding_box(entity.curve);
  const double width = 0.7 * entity.height * static_cast<double>(entity.text.size());
  const double left = entity.centred ? -0.5 * width : 0.0;
  const Vector2d turn = unit_deg(entity.angle_deg);
  Vector2d lo = Vector2d::Constant(INFINITY), hi = Vector2d::Constant(-INFINITY);
  for (const Vector2d& corner :
       {Vector2d(left, 0.0), Vector2d(left + width, 0.0), Vector2d(left, entity.height),
        Vector2d(left + width, entity.height)}) {
    const Vector2d p = turned(corner, turn) + entity.at;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

std::pair<Vector2d, Vector2d> bounding_box(const Drawing& drawing) {
  if (drawing.entities.empty()) return {Vector2d::Zero(), Vector2d::Zero()};
  Vector2d lo = Vector2d::Constant(INFINITY), hi = Vector2d::Constant(-INFINITY);
  for (const DrawingEntity& e : drawing.entities) {
    const auto [l, h] = bounding_box(e);
    lo = lo.cwiseMin(l);
    hi = hi.cwiseMax(h);
  }
  return {lo, hi};
}

}  // namespace blankflat
