#include "export/dxf.hpp"

#include <fmt/format.h>

#include <ostream>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/trimesh.hpp"
#include "dxf_writer.hpp"

namespace blankflat {

using Eigen::Vector2d;

namespace export_detail {

DxfWriter::DxfWriter(const Drawing& drawing, DxfVersion version,
                     const std::pair<Vector2d, Vector2d>& extents)
    : r2000_(version == DxfVersion::r2000), drawing_(drawing) {
  // Layer 0 must exist in every drawing.
  if (find_layer(drawing, "0") < 0) layers_.push_back({"0", 7, LineStyle::continuous});
  layers_.insert(layers_.end(), drawing.layers.begin(), drawing.layers.end());
  lo_ = extents.first;
  hi_ = extents.second;
  if (!all_finite(lo_) || !all_finite(hi_)) lo_ = hi_ = Vector2d::Zero();
}

void DxfWriter::write(std::ostream& out) {
  name_linetypes();
  allocate_handles();
  // Everything after the header first, so $HANDSEED can name the first unused handle.
  std::ostringstream body;
  out_ = &body;
  if (r2000_) {
    section("CLASSES");
    end_section();
  }
  tables();
  blocks();
  section("ENTITIES");
  for (const DrawingEntity& e : drawing_.entities) entity(e);
  end_section();
  if (r2000_) objects();
  group(0, "EOF");
  out_ = &out;
  header();
  out << body.str();
}

// --- group codes ---------------------------------------------------------------------------
void DxfWriter::group(int code, const std::string& value) {
  *out_ << fmt::format("{:>3}\n{}\n", code, value);
}
void DxfWriter::group(int code, const char* value) { group(code, std::string(value)); }
void DxfWriter::group(int code, int value) { group(code, std::to_string(value)); }
void DxfWriter::group(int code, double value) {
  // 12 significant digits: 1e-9 mm resolution on a 1 m blank, and never "nan" or ",".
  group(code, fmt::format("{:.12g}", value == 0.0 ? 0.0 : value));
}
void DxfWriter::point(int code, const Vector2d& p, bool z) {
  group(code, p.x());
  group(code + 10, p.y());
  if (z) group(code + 20, 0.0);
}
void DxfWriter::handle(int code, unsigned h) { group(code, fmt::format("{:X}", h)); }
void DxfWriter::section(const char* name) {
  group(0, "SECTION");
  group(2, name);
}
void DxfWriter::end_section() { group(0, "ENDSEC"); }
void DxfWriter::subclass(const char* name) {
  if (r2000_) group(100, name);
}

// --- layout of the drawing -----------------------------------------------------------------
void DxfWriter::allocate_handles() {
  unsigned next = 1;
  auto take = [&next] { return next++; };
  Handles& h = h_;
  for (unsigned* field :
       {&h.root,         &h.groups,       &h.layouts,        &h.plot_styles,
        &h.normal_style, &h.model_layout, &h.paper_layout,   &h.vport_table,
        &h.ltype_table,  &h.layer_table,  &h.style_table,    &h.view_table,
        &h.ucs_table,    &h.appid_table,  &h.dimstyle_table, &h.block_record_table,
        &h.vport,        &h.style,        &h.appid,          &h.dimstyle,
        &h.model_record, &h.paper_record, &h.model_block,    &h.model_end,
        &h.paper_block,  &h.paper_end}) {
    *field = take();
  }
  for (unsigned& l : h.ltypes) l = take();
  h.layers.resize(layers_.size());
  for (unsigned& l : h.layers) l = take();
  next_entity_ = next;
}

unsigned DxfWriter::entity_handle() { return next_entity_++; }

// --- entities ------------------------------------------------------------------------------

// The groups every entity starts with; `colour` 0 and style by_layer are the layer's.
void DxfWriter::head(const char* type, const std::string& layer, LineStyle style, int colour) {
  group(0, type);
  if (r2000_) {
    handle(5, entity_handle());
    handle(330, h_.model_record);
    group(100, "AcDbEntity");
  }
  group(8, layer);
  if (style != LineStyle::by_layer) group(6, linetype(style));
  if (colour > 0) group(62, colour);
}

void DxfWriter::entity(const DrawingEntity& e) {
  const std::string& layer = drawing_.layers.at(static_cast<size_t>(e.layer)).name;
  const Contour& c = e.curve;
  if (e.kind == DrawingEntity::Kind::text) {
    text(e, layer);
  } else if (c.points.empty()) {
    return;  // nothing to draw
  } else if (e.kind == DrawingEntity::Kind::line) {
    head("LINE", layer, e.style, e.colour);
    subclass("AcDbLine");
    point(10, c.points.front());
    point(11, c.points.back());
  } else if (c.is_circle) {
    head("CIRCLE", layer, e.style, e.colour);
    subclass("AcDbCircle");
    point(10, c.centre);
    group(40, c.radius);
  } else {
    polyline(c, layer, e.style, e.colour);
  }
}

void DxfWriter::polyline(const Contour& c, const std::string& layer, LineStyle style, int colour) {
  const int n = static_cast<int>(c.points.size());
  auto bulge = [&](int i) { return i < c.segment_count() ? c.bulges[i] : 0.0; };
  if (r2000_) {
    head("LWPOLYLINE", layer, style, colour);
    subclass("AcDbPolyline");
    group(90, n);
    group(70, c.closed ? 1 : 0);
    group(43, 0.0);
    for (int i = 0; i < n; ++i) {
      point(10, c.points[i], false);
      if (bulge(i) != 0.0) group(42, bulge(i));
    }
    return;
  }
  head("POLYLINE", layer, style, colour);
  group(66, 1);
  point(10, Vector2d::Zero());
  group(70, c.closed ? 1 : 0);
  for (int i = 0; i < n; ++i) {
    head("VERTEX", layer);
    point(10, c.points[i]);
    if (bulge(i) != 0.0) group(42, bulge(i));
    group(70, 0);
  }
  head("SEQEND", layer);
}

void DxfWriter::text(const DrawingEntity& e, const std::string& layer) {
  head("TEXT", layer, e.style, e.colour);
  subclass("AcDbText");
  point(10, e.at);
  group(40, e.height);
  group(1, e.text);
  if (e.angle_deg != 0.0) group(50, e.angle_deg);
  if (e.centred) {
    group(72, 1);
    point(11, e.at);
  }
  subclass("AcDbText");
}

// --- objects (R2000) -----------------------------------------------------------------------
void DxfWriter::dictionary(unsigned h, unsigned owner,
                           const std::vector<std::pair<const char*, unsigned>>& entries) {
  group(0, "DICTIONARY");
  handle(5, h);
  handle(330, owner);
  group(100, "AcDbDictionary");
  group(281, 1);
  for (const auto& [name, target] : entries) {
    group(3, name);
    handle(350, target);
  }
}

void DxfWriter::layout(unsigned h, const char* name, int order, unsigned record_handle) {
  group(0, "LAYOUT");
  handle(5, h);
  handle(330, h_.layouts);
  group(100, "AcDbPlotSettings");
  group(1, "");
  group(2, "none_device");
  group(4, "");
  group(6, "");
  for (int code = 40; code <= 49; ++code) group(code, 0.0);
  group(140, 0.0);
  group(141, 0.0);
  group(142, 1.0);
  group(143, 1.0);
  group(70, order == 0 ? 1024 : 0);
  group(72, 1);  // paper units: mm
  group(73, 0);
  group(74, 5);
  group(7, "");
  group(75, 16);
  group(147, 1.0);
  group(148, 0.0);
  group(149, 0.0);
  group(100, "AcDbLayout");
  group(1, name);
  group(70, 1);
  group(71, order);
  point(10, Vector2d::Zero(), false);
  point(11, Vector2d(420.0, 297.0), false);
  point(12, Vector2d::Zero());
  point(14, lo_);
  point(15, hi_);
  group(146, 0.0);
  point(13, Vector2d::Zero());
  group(16, 1.0);
  group(26, 0.0);
  group(36, 0.0);
  group(17, 0.0);
  group(27, 1.0);
  group(37, 0.0);
  group(76, 0);
  handle(330, record_handle);
}

void DxfWriter::objects() {
  section("OBJECTS");
  dictionary(h_.root, 0,
             {{"ACAD_GROUP", h_.groups},
              {"ACAD_LAYOUT", h_.layouts},
              {"ACAD_PLOTSTYLENAME", h_.plot_styles}});
  dictionary(h_.groups, h_.root, {});
  dictionary(h_.layouts, h_.root, {{"Model", h_.model_layout}, {"Layout1", h_.paper_layout}});
  group(0, "ACDBDICTIONARYWDFLT");
  handle(5, h_.plot_styles);
  handle(330, h_.root);
  group(100, "AcDbDictionary");
  group(281, 1);
  group(3, "Normal");
  handle(350, h_.normal_style);
  group(100, "AcDbDictionaryWithDefault");
  handle(340, h_.normal_style);
  group(0, "ACDBPLACEHOLDER");
  handle(5, h_.normal_style);
  handle(330, h_.plot_styles);
  layout(h_.model_layout, "Model", 0, h_.model_record);
  layout(h_.paper_layout, "Layout1", 1, h_.paper_record);
  end_section();
}

}  // namespace export_detail

void write_dxf(std::ostream& out, const Drawing& drawing, DxfVersion version,
               const std::pair<Vector2d, Vector2d>& extents) {
  export_detail::DxfWriter(drawing, version, extents).write(out);
}

void write_dxf(std::ostream& out, const Drawing& drawing, DxfVersion version) {
  write_dxf(out, drawing, version, bounding_box(drawing));
}

void write_dxf(const std::filesystem::path& path, const Drawing& drawing, DxfVersion version) {
  write_file_atomically(path, [&](std::ostream& out) { write_dxf(out, drawing, version); });
}

}  // namespace blankflat
