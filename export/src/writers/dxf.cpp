#include "export/dxf.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <ostream>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/trimesh.hpp"
#include "dxf_writer.hpp"

namespace blankflat {

using Eigen::Vector2d;

namespace {

// The linetypes beside Continuous: a bend's centre line, and its tangent lines.
struct Linetype {
  const char* name;  // the family; the drawing's period adds a suffix (linetype_suffix)
  const char* description;
  std::array<double, 4> pattern;  // dash lengths (> 0) and gaps (< 0), as fractions of one period
};
constexpr Linetype kCenter{"CENTER", "Center ____ _ ____ _ ____", {0.64, -0.12, 0.12, -0.12}};
constexpr Linetype kDashed{"DASHED", "Dashed __ __ __ __ __", {0.6, -0.4, 0.0, 0.0}};

// LibreCAD (libdxfrw) ignores the LTYPE table and every linetype scale: it draws a linetype
// by its name, from built-in patterns of fixed length (CENTER's period 50 mm, CENTER2's 25,
// CENTERTINY's 8; DASHED's 18, 9 and 3). The name whose period is nearest the drawing's makes
// it show the dashes too; readers that honour the table draw the table's pattern.
const char* linetype_suffix(double period) {
  return period < 14.1 ? "TINY" : period < 35.4 ? "2" : "";
}

class DxfWriter {
 public:
  DxfWriter(const Drawing& drawing, DxfVersion version,
            const std::pair<Vector2d, Vector2d>& extents)
      : r2000_(version == DxfVersion::r2000), drawing_(drawing) {
    // Layer 0 must exist in every drawing.
    if (find_layer(drawing, "0") < 0) layers_.push_back({"0", 7, LineStyle::continuous});
    layers_.insert(layers_.end(), drawing.layers.begin(), drawing.layers.end());
    lo_ = extents.first;
    hi_ = extents.second;
    if (!all_finite(lo_) || !all_finite(hi_)) lo_ = hi_ = Vector2d::Zero();
  }

  void write(std::ostream& out) {
    // One period of the dashed linetypes: a few per bend line on a bracket, not hundreds on a
    // panel.
    period_ = std::clamp((hi_ - lo_).maxCoeff() / 30.0, 2.0, 50.0);
    center_ = std::string(kCenter.name) + linetype_suffix(period_);
    dashed_ = std::string(kDashed.name) + linetype_suffix(period_);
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

 private:
  // --- group codes -------------------------------------------------------------------------
  void group(int code, const std::string& value) {
    *out_ << fmt::format("{:>3}\n{}\n", code, value);
  }
  void group(int code, const char* value) { group(code, std::string(value)); }
  void group(int code, int value) { group(code, std::to_string(value)); }
  void group(int code, double value) {
    // 12 significant digits: 1e-9 mm resolution on a 1 m blank, and never "nan" or ",".
    group(code, fmt::format("{:.12g}", value == 0.0 ? 0.0 : value));
  }
  void point(int code, const Vector2d& p, bool z = true) {
    group(code, p.x());
    group(code + 10, p.y());
    if (z) group(code + 20, 0.0);
  }
  void handle(int code, unsigned h) { group(code, fmt::format("{:X}", h)); }
  void section(const char* name) {
    group(0, "SECTION");
    group(2, name);
  }
  void end_section() { group(0, "ENDSEC"); }
  void subclass(const char* name) {
    if (r2000_) group(100, name);
  }

  // --- layout of the drawing -----------------------------------------------------------------
  struct Handles {
    unsigned root, groups, layouts, plot_styles, normal_style, model_layout, paper_layout;
    unsigned vport_table, ltype_table, layer_table, style_table, view_table, ucs_table, appid_table,
        dimstyle_table, block_record_table;
    unsigned vport, ltypes[5], style, appid, dimstyle;
    std::vector<unsigned> layers;
    unsigned model_record, paper_record, model_block, model_end, paper_block, paper_end;
  };

  void allocate_handles() {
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

  unsigned entity_handle() { return next_entity_++; }

  void header() {
    section("HEADER");
    group(9, "$ACADVER");
    group(1, r2000_ ? "AC1015" : "AC1009");
    if (r2000_) {
      group(9, "$DWGCODEPAGE");
      group(3, "ANSI_1252");
    }
    group(9, "$INSBASE");
    point(10, Vector2d::Zero());
    group(9, "$EXTMIN");
    point(10, lo_);
    group(9, "$EXTMAX");
    point(10, hi_);
    group(9, "$LIMMIN");
    point(10, lo_, false);
    group(9, "$LIMMAX");
    point(10, hi_, false);
    group(9, "$LUNITS");
    group(70, 2);
    group(9, "$LUPREC");
    group(70, 4);
    group(9, "$INSUNITS");
    group(70, 4);
    group(9, "$MEASUREMENT");
    group(70, 1);
    if (r2000_) {
      group(9, "$HANDSEED");
      handle(5, next_entity_);
    }
    end_section();
  }

  void table(const char* name, unsigned h, int count) {
    group(0, "TABLE");
    group(2, name);
    if (r2000_) {
      handle(5, h);
      handle(330, 0);
      group(100, "AcDbSymbolTable");
    }
    group(70, count);
  }
  void record(const char* type, unsigned h, unsigned table, const char* subclass_name,
              int handle_code = 5) {
    group(0, type);
    if (r2000_) {
      handle(handle_code, h);
      handle(330, table);
      group(100, "AcDbSymbolTableRecord");
      group(100, subclass_name);
    }
  }
  void end_table() { group(0, "ENDTAB"); }

  void tables() {
    section("TABLES");
    // The active viewport frames the blanks, so the file opens showing the part.
    table("VPORT", h_.vport_table, 1);
    record("VPORT", h_.vport, h_.vport_table, "AcDbViewportTableRecord");
    group(2, r2000_ ? "*Active" : "*ACTIVE");
    group(70, 0);
    point(10, Vector2d(0.0, 0.0), false);
    point(11, Vector2d(1.0, 1.0), false);
    point(12, 0.5 * (lo_ + hi_), false);
    point(13, Vector2d(0.0, 0.0), false);
    point(14, Vector2d(10.0, 10.0), false);
    point(15, Vector2d(10.0, 10.0), false);
    group(16, 0.0);
    group(26, 0.0);
    group(36, 1.0);
    point(17, Vector2d(0.0, 0.0));
    const double aspect = 1.5;
    const Vector2d size = (hi_ - lo_).cwiseMax(Vector2d(1.0, 1.0));
    group(40, 1.1 * std::max(size.y(), size.x() / aspect));
    group(41, aspect);
    group(42, 50.0);
    group(43, 0.0);
    group(44, 0.0);
    group(50, 0.0);
    group(51, 0.0);
    group(71, 0);
    group(72, 100);
    group(73, 1);
    group(74, 3);
    group(75, 0);
    group(76, 0);
    group(77, 0);
    group(78, 0);
    end_table();

    table("LTYPE", h_.ltype_table, r2000_ ? 5 : 3);
    const char* standard[] = {"ByBlock", "ByLayer", "Continuous"};
    for (int i = r2000_ ? 0 : 2; i < 3; ++i) {
      record("LTYPE", h_.ltypes[i], h_.ltype_table, "AcDbLinetypeTableRecord");
      group(2, r2000_ ? std::string(standard[i]) : std::string("CONTINUOUS"));
      group(70, 0);
      group(3, i == 2 ? "Solid line" : "");
      group(72, 65);
      group(73, 0);
      group(40, 0.0);
    }
    int index = 3;
    for (const auto& [type, name] : {std::pair{kCenter, center_}, std::pair{kDashed, dashed_}}) {
      record("LTYPE", h_.ltypes[index++], h_.ltype_table, "AcDbLinetypeTableRecord");
      group(2, name);
      group(70, 0);
      group(3, type.description);
      group(72, 65);
      const int elements = type.pattern[2] == 0.0 ? 2 : 4;
      group(73, elements);
      group(40, period_);
      for (int e = 0; e < elements; ++e) {
        group(49, type.pattern[e] * period_);
        if (r2000_) group(74, 0);
      }
    }
    end_table();

    table("LAYER", h_.layer_table, static_cast<int>(layers_.size()));
    for (size_t i = 0; i < layers_.size(); ++i) {
      record("LAYER", h_.layers[i], h_.layer_table, "AcDbLayerTableRecord");
      group(2, layers_[i].name);
      group(70, 0);
      group(62, layers_[i].colour);
      group(6, linetype(layers_[i].style == LineStyle::by_layer ? LineStyle::continuous
                                                                : layers_[i].style));
      if (r2000_) {
        group(370, -3);
        handle(390, h_.normal_style);
      }
    }
    end_table();

    table("STYLE", h_.style_table, 1);
    record("STYLE", h_.style, h_.style_table, "AcDbTextStyleTableRecord");
    group(2, r2000_ ? "Standard" : "STANDARD");
    group(70, 0);
    group(40, 0.0);
    group(41, 1.0);
    group(50, 0.0);
    group(71, 0);
    group(42, 2.5);
    group(3, "txt");
    group(4, "");
    end_table();

    table("VIEW", h_.view_table, 0);
    end_table();
    table("UCS", h_.ucs_table, 0);
    end_table();

    table("APPID", h_.appid_table, 1);
    record("APPID", h_.appid, h_.appid_table, "AcDbRegAppTableRecord");
    group(2, "ACAD");
    group(70, 0);
    end_table();

    if (r2000_) {
      table("DIMSTYLE", h_.dimstyle_table, 1);
      group(100, "AcDbDimStyleTable");
      // DIMSTYLE records carry their handle in group 105, not 5.
      record("DIMSTYLE", h_.dimstyle, h_.dimstyle_table, "AcDbDimStyleTableRecord", 105);
      group(2, "Standard");
      group(70, 0);
      end_table();

      table("BLOCK_RECORD", h_.block_record_table, 2);
      record("BLOCK_RECORD", h_.model_record, h_.block_record_table, "AcDbBlockTableRecord");
      group(2, "*Model_Space");
      handle(340, h_.model_layout);
      record("BLOCK_RECORD", h_.paper_record, h_.block_record_table, "AcDbBlockTableRecord");
      group(2, "*Paper_Space");
      handle(340, h_.paper_layout);
      end_table();
    }
    end_section();
  }

  void blocks() {
    section("BLOCKS");
    if (r2000_) {
      block("*Model_Space", h_.model_block, h_.model_end, h_.model_record);
      block("*Paper_Space", h_.paper_block, h_.paper_end, h_.paper_record);
    }
    end_section();
  }
  void block(const char* name, unsigned begin, unsigned end, unsigned owner) {
    group(0, "BLOCK");
    handle(5, begin);
    handle(330, owner);
    group(100, "AcDbEntity");
    group(8, "0");
    group(100, "AcDbBlockBegin");
    group(2, name);
    group(70, 0);
    point(10, Vector2d::Zero());
    group(3, name);
    group(1, "");
    group(0, "ENDBLK");
    handle(5, end);
    handle(330, owner);
    group(100, "AcDbEntity");
    group(8, "0");
    group(100, "AcDbBlockEnd");
  }

  // --- entities ------------------------------------------------------------------------------
  std::string linetype(LineStyle style) const {
    switch (style) {
      case LineStyle::center:
        return center_;
      case LineStyle::dashed:
        return dashed_;
      default:
        return r2000_ ? "Continuous" : "CONTINUOUS";
    }
  }

  // The groups every entity starts with; `colour` 0 and style by_layer are the layer's.
  void head(const char* type, const std::string& layer, LineStyle style = LineStyle::by_layer,
            int colour = 0) {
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

  void entity(const DrawingEntity& e) {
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

  void polyline(const Contour& c, const std::string& layer, LineStyle style, int colour) {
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

  void text(const DrawingEntity& e, const std::string& layer) {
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
  void dictionary(unsigned h, unsigned owner,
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

  void layout(unsigned h, const char* name, int order, unsigned record_handle) {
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

  void objects() {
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

 private:
  std::ostream* out_ = nullptr;
  bool r2000_;
  const Drawing& drawing_;
  std::vector<DrawingLayer> layers_;  // the drawing's, after layer 0 where it has none
  double period_ = 10.0;
  std::string center_ = kCenter.name, dashed_ = kDashed.name;  // with the period's suffix
  Vector2d lo_, hi_;
  Handles h_{};
  unsigned next_entity_ = 0;
};

}  // namespace

void write_dxf(std::ostream& out, const Drawing& drawing, DxfVersion version,
               const std::pair<Vector2d, Vector2d>& extents) {
  DxfWriter(drawing, version, extents).write(out);
}

void write_dxf(std::ostream& out, const Drawing& drawing, DxfVersion version) {
  write_dxf(out, drawing, version, bounding_box(drawing));
}

void write_dxf(const std::filesystem::path& path, const Drawing& drawing, DxfVersion version) {
  write_file_atomically(path, [&](std::ostream& out) { write_dxf(out, drawing, version); });
}

}  // namespace blankflat
