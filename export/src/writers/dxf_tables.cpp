// The DXF writer's sections before the entities: the header, the tables (viewport, linetypes,
// layers, text style, application, dimension style, block records) and the blocks.

#include <algorithm>
#include <array>
#include <string>

#include "dxf_writer.hpp"

namespace blankflat::export_detail {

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

}  // namespace

void DxfWriter::name_linetypes() {
  // One period of the dashed linetypes: a few per bend line on a bracket, not hundreds on a
  // panel.
  period_ = std::clamp((hi_ - lo_).maxCoeff() / 30.0, 2.0, 50.0);
  center_ = std::string(kCenter.name) + linetype_suffix(period_);
  dashed_ = std::string(kDashed.name) + linetype_suffix(period_);
}

std::string DxfWriter::linetype(LineStyle style) const {
  switch (style) {
    case LineStyle::center:
      return center_;
    case LineStyle::dashed:
      return dashed_;
    default:
      return r2000_ ? "Continuous" : "CONTINUOUS";
  }
}

void DxfWriter::header() {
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

void DxfWriter::table(const char* name, unsigned h, int count) {
  group(0, "TABLE");
  group(2, name);
  if (r2000_) {
    handle(5, h);
    handle(330, 0);
    group(100, "AcDbSymbolTable");
  }
  group(70, count);
}

void DxfWriter::record(const char* type, unsigned h, unsigned table, const char* subclass_name,
                       int handle_code) {
  group(0, type);
  if (r2000_) {
    handle(handle_code, h);
    handle(330, table);
    group(100, "AcDbSymbolTableRecord");
    group(100, subclass_name);
  }
}

void DxfWriter::end_table() { group(0, "ENDTAB"); }

void DxfWriter::tables() {
  section("TABLES");
  viewport_table();
  linetype_table();
  layer_table();
  style_table();
  table("VIEW", h_.view_table, 0);
  end_table();
  table("UCS", h_.ucs_table, 0);
  end_table();
  appid_table();
  if (r2000_) {
    dimstyle_table();
    block_record_table();
  }
  end_section();
}

// The active viewport frames the blanks, so the file opens showing the part.
void DxfWriter::viewport_table() {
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
}

// The standard linetypes (R2000 lists ByBlock and ByLayer beside Continuous, R12 Continuous
// alone), then the centre line's and the dashed line's.
void DxfWriter::linetype_table() {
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
}

void DxfWriter::layer_table() {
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
}

void DxfWriter::style_table() {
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
}

void DxfWriter::appid_table() {
  table("APPID", h_.appid_table, 1);
  record("APPID", h_.appid, h_.appid_table, "AcDbRegAppTableRecord");
  group(2, "ACAD");
  group(70, 0);
  end_table();
}

void DxfWriter::dimstyle_table() {
  table("DIMSTYLE", h_.dimstyle_table, 1);
  group(100, "AcDbDimStyleTable");
  // DIMSTYLE records carry their handle in group 105, not 5.
  record("DIMSTYLE", h_.dimstyle, h_.dimstyle_table, "AcDbDimStyleTableRecord", 105);
  group(2, "Standard");
  group(70, 0);
  end_table();
}

void DxfWriter::block_record_table() {
  table("BLOCK_RECORD", h_.block_record_table, 2);
  record("BLOCK_RECORD", h_.model_record, h_.block_record_table, "AcDbBlockTableRecord");
  group(2, "*Model_Space");
  handle(340, h_.model_layout);
  record("BLOCK_RECORD", h_.paper_record, h_.block_record_table, "AcDbBlockTableRecord");
  group(2, "*Paper_Space");
  handle(340, h_.paper_layout);
  end_table();
}

void DxfWriter::blocks() {
  section("BLOCKS");
  if (r2000_) {
    block("*Model_Space", h_.model_block, h_.model_end, h_.model_record);
    block("*Paper_Space", h_.paper_block, h_.paper_end, h_.paper_record);
  }
  end_section();
}

void DxfWriter::block(const char* name, unsigned begin, unsigned end, unsigned owner) {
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

}  // namespace blankflat::export_detail
