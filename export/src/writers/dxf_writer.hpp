#pragma once
// The DXF writer: the write_dxf for drawings whose extents are not their entities' bounding
// box, and the writer itself, whose sections are written in two files: the tables before the
// entities (dxf_tables.cpp) and the entities and objects (dxf.cpp).

#include <Eigen/Core>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "export/drawing.hpp"
#include "export/dxf.hpp"

namespace blankflat {

/// write_dxf(out, drawing, version) with `extents` (min, max) for $EXTMIN/$EXTMAX, the view,
/// the layouts and the linetypes' period: the blanks' leave their labels out, as they always
/// have (non-finite extents are written as zero).
void write_dxf(std::ostream& out, const Drawing& drawing, DxfVersion version,
               const std::pair<Eigen::Vector2d, Eigen::Vector2d>& extents);

namespace export_detail {

class DxfWriter {
 public:
  DxfWriter(const Drawing& drawing, DxfVersion version,
            const std::pair<Eigen::Vector2d, Eigen::Vector2d>& extents);

  void write(std::ostream& out);

 private:
  // --- group codes (dxf.cpp) -----------------------------------------------------------------
  void group(int code, const std::string& value);
  void group(int code, const char* value);
  void group(int code, int value);
  void group(int code, double value);
  void point(int code, const Eigen::Vector2d& p, bool z = true);
  void handle(int code, unsigned h);
  void section(const char* name);
  void end_section();
  void subclass(const char* name);

  // --- layout of the drawing (dxf.cpp) -------------------------------------------------------
  struct Handles {
    unsigned root, groups, layouts, plot_styles, normal_style, model_layout, paper_layout;
    unsigned vport_table, ltype_table, layer_table, style_table, view_table, ucs_table, appid_table,
        dimstyle_table, block_record_table;
    unsigned vport, ltypes[5], style, appid, dimstyle;
    std::vector<unsigned> layers;
    unsigned model_record, paper_record, model_block, model_end, paper_block, paper_end;
  };
  void allocate_handles();
  unsigned entity_handle();

  // --- linetypes, header, tables and blocks (dxf_tables.cpp) ---------------------------------
  void name_linetypes();
  std::string linetype(LineStyle style) const;
  void header();
  void table(const char* name, unsigned h, int count);
  void record(const char* type, unsigned h, unsigned table, const char* subclass_name,
              int handle_code = 5);
  void end_table();
  void tables();
  void viewport_table();
  void linetype_table();
  void layer_table();
  void style_table();
  void appid_table();
  void dimstyle_table();
  void block_record_table();
  void blocks();
  void block(const char* name, unsigned begin, unsigned end, unsigned owner);

  // --- entities (dxf.cpp) --------------------------------------------------------------------
  void head(const char* type, const std::string& layer, LineStyle style = LineStyle::by_layer,
            int colour = 0);
  void entity(const DrawingEntity& e);
  void polyline(const Contour& c, const std::string& layer, LineStyle style, int colour);
  void text(const DrawingEntity& e, const std::string& layer);

  // --- objects (R2000, dxf.cpp) --------------------------------------------------------------
  void dictionary(unsigned h, unsigned owner,
                  const std::vector<std::pair<const char*, unsigned>>& entries);
  void layout(unsigned h, const char* name, int order, unsigned record_handle);
  void objects();

  std::ostream* out_ = nullptr;
  bool r2000_;
  const Drawing& drawing_;
  std::vector<DrawingLayer> layers_;  // the drawing's, after layer 0 where it has none
  double period_ = 0.0;               // of the dashed linetypes, mm (name_linetypes)
  std::string center_, dashed_;       // their names, with the period's suffix (name_linetypes)
  Eigen::Vector2d lo_, hi_;
  Handles h_{};
  unsigned next_entity_ = 0;
};

}  // namespace export_detail

}  // namespace blankflat
