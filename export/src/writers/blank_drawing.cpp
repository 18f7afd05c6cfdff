// The drawing of blanks that write_dxf writes: each role's entities on its layer, in its
// linetype.

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "core/atomic_file.hpp"
#include "dxf_writer.hpp"
#include "export/countersinks.hpp"
#include "export/dxf.hpp"
#include "export/forms.hpp"

namespace blankflat {

using Eigen::Vector2d;

namespace {

// Centre lines draw in CENTER and tangent lines in DASHED by their layer too, for readers
// that ignore an entity's own linetype; a layer shared with other roles stays continuous.
LineStyle style_of(const LayerSet& set, const std::string& name) {
  auto only = [&](std::initializer_list<LayerRole> roles) {
    bool used = false;
    for (int r = 0; r < kLayerRoles; ++r) {
      if (set.layers[r].name != name) continue;
      if (std::find(roles.begin(), roles.end(), static_cast<LayerRole>(r)) == roles.end())
        return false;
      used = true;
    }
    return used;
  };
  if (only({LayerRole::bend_up, LayerRole::bend_down})) return LineStyle::center;
  if (only({LayerRole::bend_tangent}) || only({LayerRole::countersinks}) ||
      only({LayerRole::forms}))
    return LineStyle::dashed;
  return LineStyle::continuous;
}

class BlankDrawing {
 public:
  explicit BlankDrawing(const DxfOptions& options) : options_(options) {
    // Layer 0 must exist in every drawing; the cut geometry never goes there. Roles may share a
    // layer; the first role's colour wins.
    std::vector<std::string> names{"0"};
    drawing_.layers.push_back({"0", 7, style_of(options.layers, "0")});
    for (int r = 0; r < kLayerRoles; ++r) {
      const Layer& layer = options.layers.layers[r];
      const auto found = std::find(names.begin(), names.end(), layer.name);
      role_layer_[r] = static_cast<int>(found - names.begin());
      if (found != names.end()) continue;
      names.push_back(layer.name);
      drawing_.layers.push_back(
          {dxf_text(layer.name), layer.colour, style_of(options.layers, layer.name)});
    }
  }

  // The drawing and its extents: the outer contours' and the notes'.
  std::pair<Drawing, std::pair<Vector2d, Vector2d>> draw(const std::vector<Blank>& blanks) {
    lo_ = Vector2d::Constant(INFINITY);
    hi_ = Vector2d::Constant(-INFINITY);
    for (size_t b = 0; b < blanks.size(); ++b) {
      blank(blanks[b], blanks.size() > 1 ? fmt::format(" ({})", b) : "");
    }
    return {std::move(drawing_), {lo_, hi_}};
  }

 private:
  void blank(const Blank& blank, const std::string& suffix) {
    const DrawingContent& content = options_.content;
    const auto [l, h] = bounding_box(blank.outer);  // holes and features lie inside it
    lo_ = lo_.cwiseMin(l);
    hi_ = hi_.cwiseMax(h);
    curve(blank.outer, LayerRole::outline);
    for (const Contour& hole : blank.holes) curve(hole, LayerRole::holes);
    for (const FaceLine& line : blank.face_lines) {
      if (is_bend_tangent(blank, line)) {
        if (draws_tangent_lines(content.bend_lines))
          curve(line.curve, LayerRole::bend_tangent, LineStyle::dashed);
      } else if (content.face_lines) {
        curve(line.curve, LayerRole::face_lines);
      }
    }
    const auto places =
        content.bend_labels ? place_bend_labels(blank) : std::vector<std::optional<LabelPlace>>{};
    for (size_t i = 0; i < blank.bend_lines.size(); ++i) {
      const BendLine& bend = blank.bend_lines[i];
      const LayerRole role = bend.up ? LayerRole::bend_up : LayerRole::bend_down;
      if (draws_centre_lines(content.bend_lines)) {
        for (const auto& [from, to] : drawn_pieces(bend))
          segment(from, to, role, LineStyle::center);
      }
      if (!content.bend_labels) continue;
      if (const auto& place = places[i]) {
        // In its bend line's colour, as the SVG draws it: up and down apart at a glance.
        text(place->at, place->height, dxf_text(bend.label), LayerRole::bend_notes,
             place->angle_deg, true, options_.layers[role].colour);
      }
    }
    if (content.center_marks) {
      for (const Contour& hole : blank.holes) {
        if (!hole.is_circle) continue;
        const double arm = 0.5 * hole.radius;
        segment(hole.centre - Vector2d(arm, 0.0), hole.centre + Vector2d(arm, 0.0),
                LayerRole::center_marks);
        segment(hole.centre - Vector2d(0.0, arm), hole.centre + Vector2d(0.0, arm),
                LayerRole::center_marks);
      }
    }
    for (const CountersinkMark& mark : blank.countersinks) {
      // Dashed, so that no one takes it for a contour to cut.
      const double radius = 0.5 * mark.diameter;
      curve(circle_contour(mark.centre, radius, true), LayerRole::countersinks, LineStyle::dashed);
      if (!content.bend_labels) continue;
      const double height = countersink_label_height(mark);
      text(mark.centre + Vector2d(radius, radius) + Vector2d::Constant(0.3 * height), height,
           dxf_text(mark.label), LayerRole::countersinks);
    }
    for (const FormMark& mark : blank.forms) {
      // Dashed too: a form tool's outline, not a cut.
      for (const Contour& piece : mark.outline) curve(piece, LayerRole::forms, LineStyle::dashed);
      if (!content.bend_labels) continue;
      const double height = form_label_height(mark);
      text(mark.centre - Vector2d(0.0, 0.5 * height), height, dxf_text(mark.label),
           LayerRole::forms, 0.0, true);
    }
    if (options_.notes) notes(blank, suffix);
  }

  // Name, thickness and area in lines below the blank, sized to it.
  void notes(const Blank& blank, const std::string& suffix) {
    const auto [lo, hi] = bounding_box(blank.outer);
    const double height = std::clamp(0.03 * std::max(hi.x() - lo.x(), hi.y() - lo.y()), 1.0, 20.0);
    double area = signed_area(blank.outer);
    for (const Contour& h : blank.holes) area += signed_area(h);
    std::vector<std::string> lines;
    lines.push_back(dxf_text(options_.part_name.empty() ? "blank" : options_.part_name) + suffix);
    if (options_.thickness > 0.0)
      lines.push_back(fmt::format("thickness {:.4g} mm", options_.thickness));
    lines.push_back(fmt::format("area {:.1f} mm2", area));
    for (size_t i = 0; i < lines.size(); ++i) {
      text(Vector2d(lo.x(), lo.y() - (1.6 * static_cast<double>(i) + 2.0) * height), height,
           lines[i], LayerRole::notes);
      // The estimate of bounding_box(entity), good enough for a zoom.
      const auto [l, h] = bounding_box(drawing_.entities.back());
      lo_ = lo_.cwiseMin(l);
      hi_ = hi_.cwiseMax(h);
    }
  }

  DrawingEntity& add(DrawingEntity::Kind kind, LayerRole role, LineStyle style) {
    DrawingEntity& e = drawing_.entities.emplace_back();
    e.kind = kind;
    e.layer = role_layer_[static_cast<size_t>(role)];
    e.style = style;
    return e;
  }

  void curve(const Contour& c, LayerRole role, LineStyle style = LineStyle::by_layer) {
    add(DrawingEntity::Kind::curve, role, style).curve = c;
  }

  void segment(const Vector2d& a, const Vector2d& b, LayerRole role,
               LineStyle style = LineStyle::by_layer) {
    Contour& c = add(DrawingEntity::Kind::line, role, style).curve;
    c.points = {a, b};
    c.bulges = {0.0};
    c.closed = false;
  }

  // `colour` (an ACI, 0: the layer's) overrides the layer's colour.
  void text(const Vector2d& at, double height, const std::string& text, LayerRole role,
            double angle_deg = 0.0, bool centred = false, int colour = 0) {
    DrawingEntity& e = add(DrawingEntity::Kind::text, role, LineStyle::by_layer);
    e.at = at;
    e.height = height;
    e.text = text;
    e.angle_deg = angle_deg;
    e.centred = centred;
    e.colour = colour;
  }

  const DxfOptions& options_;
  Drawing drawing_;
  std::array<int, kLayerRoles> role_layer_{};  // each role's index into drawing_.layers
  Vector2d lo_, hi_;                           // the extents
};

}  // namespace

void write_dxf(std::ostream& out, const std::vector<Blank>& blanks, const DxfOptions& options) {
  const auto [drawing, extents] = BlankDrawing(options).draw(blanks);
  write_dxf(out, drawing, options.version, extents);
}

void write_dxf(const std::filesystem::path& path, const std::vector<Blank>& blanks,
               const DxfOptions& options) {
  write_file_atomically(path, [&](std::ostream& out) { write_dxf(out, blanks, options); });
}

}  // namespace blankflat
